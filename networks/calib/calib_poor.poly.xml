<?xml version="1.0" encoding="UTF-8"?>
<!-- Source polygons and POIs (SUMO additional file); edit freely. -->
<additional>
    <poi id="tn0" type="tree" color="0.1,0.5,0.1" x="-12.48" y="15.73"/>
    <poi id="tn1" type="tree" color="0.1,0.5,0.1" x="20.36" y="11.90"/>
    <poi id="tn2" type="tree" color="0.1,0.5,0.1" x="55.61" y="12.15"/>
    <poi id="tn3" type="tree" color="0.1,0.5,0.1" x="95.67" y="11.58"/>
    <poi id="tn4" type="tree" color="0.1,0.5,0.1" x="139.11" y="15.29"/>
    <poi id="tn5" type="tree" color="0.1,0.5,0.1" x="169.16" y="13.71"/>
    <poi id="tn6" type="tree" color="0.1,0.5,0.1" x="200.76" y="12.29"/>
    <poi id="tn7" type="tree" color="0.1,0.5,0.1" x="237.01" y="13.27"/>
    <poi id="tn8" type="tree" color="0.1,0.5,0.1" x="274.04" y="15.64"/>
    <poi id="ts0" type="tree" color="0.1,0.5,0.1" x="-14.36" y="-14.35"/>
    <poi id="ts1" type="tree" color="0.1,0.5,0.1" x="29.84" y="-15.61"/>
    <poi id="ts2" type="tree" color="0.1,0.5,0.1" x="73.04" y="-11.32"/>
    <poi id="ts3" type="tree" color="0.1,0.5,0.1" x="117.09" y="-14.25"/>
    <poi id="ts4" type="tree" color="0.1,0.5,0.1" x="160.16" y="-13.04"/>
    <poi id="ts5" type="tree" color="0.1,0.5,0.1" x="193.45" y="-14.96"/>
    <poi id="ts6" type="tree" color="0.1,0.5,0.1" x="233.38" y="-14.89"/>
    <poi id="ts7" type="tree" color="0.1,0.5,0.1" x="266.40" y="-11.67"/>
</additional>
