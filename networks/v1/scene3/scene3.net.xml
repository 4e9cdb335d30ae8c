<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T16:31:19.552069+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/networks/scene3/scene3.nod.xml"/>
        <edge-files value="/work/main/networks/scene3/scene3.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/networks/scene3/scene3.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,320.00,0.00" origBoundary="0.00,0.00,320.00,0.00" projParameter="!"/>

    <edge id="main" from="west" to="east" priority="-1" spreadType="center">
        <lane id="main_0" index="0" speed="13.89" length="320.00" width="3.50" shape="0.00,-3.50 320.00,-3.50"/>
        <lane id="main_1" index="1" speed="13.89" length="320.00" width="3.50" shape="0.00,0.00 320.00,0.00"/>
        <lane id="main_2" index="2" speed="13.89" length="320.00" width="3.50" shape="0.00,3.50 320.00,3.50"/>
    </edge>

    <junction id="east" type="dead_end" x="320.00" y="0.00" incLanes="main_0 main_1 main_2" intLanes="" shape="320.00,-5.25 320.00,5.25"/>
    <junction id="west" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,5.25 0.00,-5.25"/>

</net>
