<?xml version="1.0" encoding="UTF-8"?>
<!-- Scene 3: buildings mostly on the left (north), sparse trees on the right; a van
     drives alongside the ego in the left lane and a car just ahead in the right lane. -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" height="1.5" maxSpeed="8.0" speedDev="0" sigma="0.2"/>
    <vType id="van" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8.0" speedDev="0" sigma="0.2"/>
    <route id="main" edges="main"/>
    <vehicle id="ego" type="ego_car" route="main" depart="0" departPos="30" departLane="1" departSpeed="0">
        <param key="ladfn.ego" value="true"/>
        <param key="ladfn.run_length" value="200"/>
        <param key="ladfn.speed" value="8"/>
    </vehicle>
    <vehicle id="van" type="van" route="main" depart="0" departPos="35" departLane="2" departSpeed="0"/>
    <vehicle id="car" type="car" route="main" depart="0" departPos="44" departLane="0" departSpeed="0"/>
</routes>
