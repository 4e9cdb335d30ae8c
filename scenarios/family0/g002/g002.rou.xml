<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g002: 4 lanes, straight, 340 m, ego lane 1; rich 0-80 m left 22.2 m, poor 80-188 m, rich 188-263 m left 23 m, poor 263-388 m; static -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="1" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="340.5"/><param key="ladfn.speed" value="8"/></vehicle>
</routes>
