<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g007: 4 lanes, bend +39 deg, 436 m, ego lane 1; poor 0-72 m, rich 72-164 m left 22.9 m, poor 164-308 m, rich 308-372 m right 22.6 m, poor 372-443 m; van lane +1 gap -1.5 m 8 m/s -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="van_8" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8" speedDev="0" sigma="0.2"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="1" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="436.4"/><param key="ladfn.speed" value="8"/></vehicle>
    <vehicle id="van0" type="van_8" route="ego_route" depart="0" departPos="28.5" departLane="2" departSpeed="0"/>
</routes>
