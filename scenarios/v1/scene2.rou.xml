<?xml version="1.0" encoding="UTF-8"?>
<!-- Scene 2: a 60-degree left bend; buildings on the outer side, trees on the inner; three vehicles around the ego. -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" height="1.5" maxSpeed="8.0" speedDev="0" sigma="0.2"/>
    <vType id="fast_car" vClass="passenger" length="4.5" width="1.8" height="1.5" maxSpeed="9.5" speedDev="0" sigma="0.2"/>
    <vType id="van" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8.0" speedDev="0" sigma="0.2"/>
    <route id="main" edges="approach bend exit"/>
    <vehicle id="ego" type="ego_car" route="main" depart="0" departPos="20" departLane="1" departSpeed="0">
        <param key="ladfn.ego" value="true"/>
        <param key="ladfn.run_length" value="300"/>
        <param key="ladfn.speed" value="8"/>
    </vehicle>
    <vehicle id="van" type="van" route="main" depart="0" departPos="26" departLane="2" departSpeed="0"/>
    <vehicle id="car_ahead" type="car" route="main" depart="0" departPos="32" departLane="1" departSpeed="0"/>
    <vehicle id="car_right" type="car" route="main" depart="0" departPos="18" departLane="0" departSpeed="0"/>
</routes>
