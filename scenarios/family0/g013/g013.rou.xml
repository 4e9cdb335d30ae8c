<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g013: 4 lanes, straight, 270 m, ego lane 2; poor 0-100 m, rich 100-203 m left 23.3 m, poor 203-359 m; van lane +1 gap +7.8 m 8 m/s; van lane -1 gap +4.2 m 8 m/s -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="van_8" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8" speedDev="0" sigma="0.2"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="2" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="270.3"/><param key="ladfn.speed" value="8"/></vehicle>
    <vehicle id="van0" type="van_8" route="ego_route" depart="0" departPos="37.8" departLane="3" departSpeed="0"/>
    <vehicle id="van1" type="van_8" route="ego_route" depart="0" departPos="34.2" departLane="1" departSpeed="0"/>
</routes>
