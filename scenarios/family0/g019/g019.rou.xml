<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g019: 3 lanes, bend -27 deg, 215 m, ego lane 1; rich 0-76 m left 23.4 m, poor 76-215 m, rich 215-308 m right 22.6 m; van lane +1 gap +3.5 m 8 m/s -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="van_8" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8" speedDev="0" sigma="0.2"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="1" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="215.1"/><param key="ladfn.speed" value="8"/></vehicle>
    <vehicle id="van0" type="van_8" route="ego_route" depart="0" departPos="33.5" departLane="2" departSpeed="0"/>
</routes>
