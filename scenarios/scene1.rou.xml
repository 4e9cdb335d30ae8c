<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: scene1: 3 lanes, straight, 200 m, ego lane 1; rich 0-80 m left 23 m, poor 80-140 m, rich 140-240 m right 23 m; static static; the rich side switches halfway -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="1" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="200"/><param key="ladfn.speed" value="8"/></vehicle>
</routes>
