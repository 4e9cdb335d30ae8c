<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g009: 3 lanes, bend +29 deg, 368 m, ego lane 1; rich 0-84 m left 22.8 m, poor 84-224 m, rich 224-343 m right 22.2 m, poor 343-487 m; static -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="1" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="367.8"/><param key="ladfn.speed" value="8"/></vehicle>
</routes>
