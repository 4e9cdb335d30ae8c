<?xml version="1.0" encoding="UTF-8"?>
<!-- The ego starting among parked vans: four in the right lane and four in the left, nose
     to tail (2.2 m apart), from 9 m behind the ego's front to 21 m ahead of it; they never
     move. Driven with +F (tools/calibrate_odometry.py (l)): their points are filtered out,
     so the start sees the road ahead and behind and what shows between and over the vans. -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="van" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8" speedDev="0" sigma="0"/>
    <route id="main" edges="main"/>
    <vehicle id="ego" type="ego_car" route="main" depart="0" departPos="30" departLane="1" departSpeed="0">
        <param key="ladfn.ego" value="true"/>
        <param key="ladfn.run_length" value="150"/>
        <param key="ladfn.speed" value="8"/>
    </vehicle>
    <vehicle id="parked_0_27" type="van" route="main" depart="0" departPos="27" departLane="0" departSpeed="0"><stop lane="main_0" endPos="27" duration="100000"/></vehicle>
    <vehicle id="parked_0_35" type="van" route="main" depart="0" departPos="35" departLane="0" departSpeed="0"><stop lane="main_0" endPos="35" duration="100000"/></vehicle>
    <vehicle id="parked_0_43" type="van" route="main" depart="0" departPos="43" departLane="0" departSpeed="0"><stop lane="main_0" endPos="43" duration="100000"/></vehicle>
    <vehicle id="parked_0_51" type="van" route="main" depart="0" departPos="51" departLane="0" departSpeed="0"><stop lane="main_0" endPos="51" duration="100000"/></vehicle>
    <vehicle id="parked_2_27" type="van" route="main" depart="0" departPos="27" departLane="2" departSpeed="0"><stop lane="main_2" endPos="27" duration="100000"/></vehicle>
    <vehicle id="parked_2_35" type="van" route="main" depart="0" departPos="35" departLane="2" departSpeed="0"><stop lane="main_2" endPos="35" duration="100000"/></vehicle>
    <vehicle id="parked_2_43" type="van" route="main" depart="0" departPos="43" departLane="2" departSpeed="0"><stop lane="main_2" endPos="43" duration="100000"/></vehicle>
    <vehicle id="parked_2_51" type="van" route="main" depart="0" departPos="51" departLane="2" departSpeed="0"><stop lane="main_2" endPos="51" duration="100000"/></vehicle>
</routes>
