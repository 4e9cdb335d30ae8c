<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g015: 4 lanes, straight, 410 m, ego lane 2; poor 0-158 m, rich 158-263 m right 23.1 m, poor 263-417 m; van lane -1 gap +5.3 m 8 m/s -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="van_8" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8" speedDev="0" sigma="0.2"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="2" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="410.5"/><param key="ladfn.speed" value="8"/></vehicle>
    <vehicle id="van0" type="van_8" route="ego_route" depart="0" departPos="35.3" departLane="1" departSpeed="0"/>
</routes>
