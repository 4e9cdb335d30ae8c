<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g000: 4 lanes, straight, 116 m, ego lane 2; poor 0-69 m, rich 69-165 m right 23.5 m; static -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="2" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="116.4"/><param key="ladfn.speed" value="8"/></vehicle>
</routes>
