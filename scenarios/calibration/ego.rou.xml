<?xml version="1.0" encoding="UTF-8"?>
<!-- The ego alone, for the calibration stretches (tools/calibrate_odometry.py). -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <route id="main" edges="main"/>
    <vehicle id="ego" type="ego_car" route="main" depart="0" departPos="30" departLane="1" departSpeed="0">
        <param key="ladfn.ego" value="true"/>
        <param key="ladfn.run_length" value="150"/>
        <param key="ladfn.speed" value="8"/>
    </vehicle>
</routes>
