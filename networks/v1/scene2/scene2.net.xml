<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T16:31:19.096152+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/networks/scene2/scene2.nod.xml"/>
        <edge-files value="/work/main/networks/scene2/scene2.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/networks/scene2/scene2.net.xml"/>
        <output.street-names value="false"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
        <junctions.corner-detail value="5"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,288.56,201.24" origBoundary="0.00,0.00,288.56,201.24" projParameter="!"/>

    <edge id=":b_0" function="internal">
        <lane id=":b_0_0" index="0" speed="13.89" length="0.28" width="3.50" shape="79.86,-3.50 80.21,-3.50"/>
        <lane id=":b_0_1" index="1" speed="13.89" length="0.28" width="3.50" shape="79.86,0.00 80.14,0.00"/>
        <lane id=":b_0_2" index="2" speed="13.89" length="0.28" width="3.50" shape="79.86,3.50 80.06,3.50"/>
    </edge>
    <edge id=":c_0" function="internal">
        <lane id=":c_0_0" index="0" speed="13.89" length="0.28" width="3.50" shape="221.48,78.07 221.66,78.37"/>
        <lane id=":c_0_1" index="1" speed="13.89" length="0.28" width="3.50" shape="218.49,79.88 218.63,80.12"/>
        <lane id=":c_0_2" index="2" speed="13.89" length="0.28" width="3.50" shape="215.50,81.70 215.60,81.87"/>
    </edge>

    <edge id="approach" from="a" to="b" priority="-1" spreadType="center">
        <lane id="approach_0" index="0" speed="13.89" length="79.86" width="3.50" shape="0.00,-3.50 79.86,-3.50"/>
        <lane id="approach_1" index="1" speed="13.89" length="79.86" width="3.50" shape="0.00,0.00 79.86,0.00"/>
        <lane id="approach_2" index="2" speed="13.89" length="79.86" width="3.50" shape="0.00,3.50 79.86,3.50"/>
    </edge>
    <edge id="bend" from="b" to="c" priority="-1" spreadType="center" shape="80.00,0.00 86.98,0.15 93.94,0.61 100.88,1.37 107.78,2.43 114.63,3.79 121.41,5.45 128.11,7.40 134.72,9.65 141.23,12.18 147.62,14.99 153.88,18.08 160.00,21.44 165.97,25.06 171.77,28.94 177.40,33.06 182.85,37.43 188.09,42.04 193.14,46.86 197.96,51.91 202.57,57.15 206.94,62.60 211.06,68.23 214.94,74.03 218.56,80.00">
        <lane id="bend_0" index="0" speed="13.89" length="167.26" width="3.50" shape="80.21,-3.50 87.13,-3.35 94.25,-2.88 101.34,-2.10 108.39,-1.02 115.39,0.37 122.32,2.07 129.16,4.06 135.92,6.36 142.57,8.95 149.10,11.82 155.50,14.98 161.75,18.41 167.85,22.11 173.78,26.07 179.53,30.28 185.10,34.75 190.46,39.46 195.62,44.38 200.54,49.54 205.25,54.90 209.72,60.47 213.93,66.22 217.89,72.15 221.48,78.07"/>
        <lane id="bend_1" index="1" speed="13.89" length="167.26" width="3.50" shape="80.14,0.00 86.98,0.15 93.94,0.61 100.88,1.37 107.78,2.43 114.63,3.79 121.41,5.45 128.11,7.40 134.72,9.65 141.23,12.18 147.62,14.99 153.88,18.08 160.00,21.44 165.97,25.06 171.77,28.94 177.40,33.06 182.85,37.43 188.09,42.04 193.14,46.86 197.96,51.91 202.57,57.15 206.94,62.60 211.06,68.23 214.94,74.03 218.49,79.88"/>
        <lane id="bend_2" index="2" speed="13.89" length="167.26" width="3.50" shape="80.06,3.50 86.83,3.65 93.63,4.10 100.42,4.84 107.17,5.88 113.87,7.21 120.50,8.83 127.06,10.74 133.52,12.94 139.89,15.41 146.14,18.16 152.26,21.18 158.25,24.47 164.09,28.01 169.76,31.81 175.27,35.84 180.60,40.11 185.72,44.62 190.66,49.34 195.38,54.28 199.89,59.40 204.16,64.73 208.19,70.24 211.99,75.91 215.50,81.70"/>
    </edge>
    <edge id="exit" from="c" to="d" priority="-1" spreadType="center">
        <lane id="exit_0" index="0" speed="13.89" length="139.86" width="3.50" shape="221.66,78.37 291.59,199.49"/>
        <lane id="exit_1" index="1" speed="13.89" length="139.86" width="3.50" shape="218.63,80.12 288.56,201.24"/>
        <lane id="exit_2" index="2" speed="13.89" length="139.86" width="3.50" shape="215.60,81.87 285.53,202.99"/>
    </edge>

    <junction id="a" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,5.25 0.00,-5.25"/>
    <junction id="b" type="priority" x="80.00" y="0.00" incLanes="approach_0 approach_1 approach_2" intLanes=":b_0_0 :b_0_1 :b_0_2" shape="80.03,5.25 80.25,-5.25 79.86,-5.25 79.86,5.25">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="c" type="priority" x="218.56" y="80.00" incLanes="bend_0 bend_1 bend_2" intLanes=":c_0_0 :c_0_1 :c_0_2" shape="214.08,82.74 223.18,77.49 222.98,77.16 214.00,82.60">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="d" type="dead_end" x="288.56" y="201.24" incLanes="exit_0 exit_1 exit_2" intLanes="" shape="293.11,198.61 284.01,203.87"/>

    <connection from="approach" to="bend" fromLane="0" toLane="0" via=":b_0_0" dir="s" state="M"/>
    <connection from="approach" to="bend" fromLane="1" toLane="1" via=":b_0_1" dir="s" state="M"/>
    <connection from="approach" to="bend" fromLane="2" toLane="2" via=":b_0_2" dir="s" state="M"/>
    <connection from="bend" to="exit" fromLane="0" toLane="0" via=":c_0_0" dir="s" state="M"/>
    <connection from="bend" to="exit" fromLane="1" toLane="1" via=":c_0_1" dir="s" state="M"/>
    <connection from="bend" to="exit" fromLane="2" toLane="2" via=":c_0_2" dir="s" state="M"/>

    <connection from=":b_0" to="bend" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":b_0" to="bend" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":b_0" to="bend" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":c_0" to="exit" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":c_0" to="exit" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":c_0" to="exit" fromLane="2" toLane="2" dir="s" state="M"/>

</net>
