<?xml version="1.0" encoding="UTF-8"?>
<!-- written by tools/make_scenario.py: g014: 4 lanes, straight, 439 m, ego lane 2; poor 0-117 m, rich 117-225 m left 22.5 m, poor 225-361 m, rich 361-478 m left 22.5 m; van lane +1 gap +2.4 m 8 m/s -->
<routes>
    <vType id="ego_car" vClass="passenger" length="4.6" width="1.9" height="1.5" maxSpeed="20"/>
    <vType id="van_8" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8" speedDev="0" sigma="0.2"/>
    <route id="ego_route" edges="road"/>
    <vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="30" departLane="2" departSpeed="0"><param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="439.1"/><param key="ladfn.speed" value="8"/></vehicle>
    <vehicle id="van0" type="van_8" route="ego_route" depart="0" departPos="32.4" departLane="3" departSpeed="0"/>
</routes>
