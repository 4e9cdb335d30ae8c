<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g016: 3 lanes, bend +49 deg, 473 m, ego lane 1; rich 0-62 m left 23.8 m, poor 62-156 m, rich 156-239 m left 22.6 m, poor 239-305 m, rich 305-405 m right 24 m, poor 405-549 m; van lane +1 gap -0.2 m 8 m/s; van lane -1 gap +1.5 m 8 m/s -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="van_8" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8" speedDev="0" sigma="0.2"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="1" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="472.7"/><param key="ladfn.speed" value="8"/></vehicle>
    <vehicle id="van0" type="van_8" route="ego_route" depart="0" departPos="29.8" departLane="2" departSpeed="0"/>
    <vehicle id="van1" type="van_8" route="ego_route" depart="0" departPos="31.5" departLane="0" departSpeed="0"/>
</routes>
