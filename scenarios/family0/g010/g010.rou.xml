<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g010: 3 lanes, straight, 347 m, ego lane 1; rich 0-97 m right 22 m, poor 97-256 m, rich 256-325 m right 22.5 m, poor 325-463 m; static -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="1" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="346.9"/><param key="ladfn.speed" value="8"/></vehicle>
</routes>
