<?xml version="1.0" encoding="UTF-8"?>
<!-- The ego with two vehicles within 10 m at its speed: a van in the left lane just
     ahead and a van in its own lane ahead; both are seen squarely from behind. -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="van" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8" accel="4" decel="4.5" speedDev="0" sigma="0"/>
    <route id="main" edges="main"/>
    <vehicle id="ego" type="ego_car" route="main" depart="0" departPos="30" departLane="1" departSpeed="0">
        <param key="ladfn.ego" value="true"/>
        <param key="ladfn.run_length" value="150"/>
        <param key="ladfn.speed" value="8"/>
    </vehicle>
    <vehicle id="van_left" type="van" route="main" depart="0" departPos="36" departLane="2" departSpeed="0"/>
    <vehicle id="van_ahead" type="van" route="main" depart="0" departPos="39" departLane="1" departSpeed="0"/>
</routes>
