<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: scene4: 3 lanes, straight, 350 m, ego lane 1; rich 0-100 m right 23 m, poor 100-250 m, rich 250-350 m left 23 m; static static; a 150 m poor stretch between rich blocks on opposite sides -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="1" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="350"/><param key="ladfn.speed" value="8"/></vehicle>
</routes>
