<?xml version="1.0" encoding="UTF-8"?>
<!-- Source polygons and POIs (SUMO additional file); edit freely. -->
<additional>
    <poly id="an0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="-6.65,10.44 13.04,10.44 13.04,21.73 -6.65,21.73">
        <param key="height" value="11.1"/>
    </poly>
    <poly id="an1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="20.46,9.67 36.24,9.67 36.24,23.54 20.46,23.54">
        <param key="height" value="23.0"/>
    </poly>
    <poly id="an2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="43.77,10.42 55.83,10.42 55.83,16.21 65.33,16.21 65.33,21.73 43.77,21.73">
        <param key="height" value="17.2"/>
    </poly>
    <poly id="an3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="71.70,11.93 85.42,11.93 85.42,26.12 71.70,26.12">
        <param key="height" value="10.0"/>
    </poly>
    <poly id="an4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="89.56,11.67 106.03,11.67 106.03,25.96 89.56,25.96">
        <param key="height" value="23.0"/>
    </poly>
    <poly id="an5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="111.30,10.85 120.00,10.85 120.00,25.03 111.30,25.03">
        <param key="height" value="16.8"/>
    </poly>
    <poly id="as0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="-9.81,-11.74 3.72,-11.74 3.72,-24.13 -9.81,-24.13">
        <param key="height" value="14.0"/>
    </poly>
    <poly id="as1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="8.83,-9.80 24.09,-9.80 24.09,-23.46 8.83,-23.46">
        <param key="height" value="17.1"/>
    </poly>
    <poly id="as2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="31.56,-11.60 52.23,-11.60 52.23,-27.50 31.56,-27.50">
        <param key="height" value="15.9"/>
    </poly>
    <poly id="as3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="55.67,-10.50 66.40,-10.50 66.40,-19.74 75.35,-19.74 75.35,-26.42 55.67,-26.42">
        <param key="height" value="13.8"/>
    </poly>
    <poly id="as4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="79.91,-11.94 95.42,-11.94 95.42,-26.69 79.91,-26.69">
        <param key="height" value="24.1"/>
    </poly>
    <poly id="as5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="102.74,-11.34 115.00,-11.34 115.00,-22.95 102.74,-22.95">
        <param key="height" value="15.2"/>
    </poly>
    <poly id="cn0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="281.66,11.96 300.37,11.96 300.37,25.98 281.66,25.98">
        <param key="height" value="18.5"/>
    </poly>
    <poly id="cn1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="306.28,10.75 314.54,10.75 314.54,16.86 320.76,16.86 320.76,23.44 306.28,23.44">
        <param key="height" value="10.4"/>
    </poly>
    <poly id="cn2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="325.25,10.79 341.44,10.79 341.44,22.39 325.25,22.39">
        <param key="height" value="10.9"/>
    </poly>
    <poly id="cn3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="345.95,10.38 360.89,10.38 360.89,22.29 345.95,22.29">
        <param key="height" value="23.9"/>
    </poly>
    <poly id="cn4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="365.42,10.27 374.80,10.27 374.80,18.12 386.52,18.12 386.52,24.11 365.42,24.11">
        <param key="height" value="21.8"/>
    </poly>
    <poly id="cn5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="390.00,11.80 413.82,11.80 413.82,24.76 390.00,24.76">
        <param key="height" value="20.1"/>
    </poly>
    <poly id="cn6" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="419.72,11.24 430.00,11.24 430.00,24.68 419.72,24.68">
        <param key="height" value="16.4"/>
    </poly>
    <poly id="cs0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="285.72,-9.64 308.95,-9.64 308.95,-22.32 285.72,-22.32">
        <param key="height" value="9.5"/>
    </poly>
    <poly id="cs1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="313.67,-10.98 336.20,-10.98 336.20,-23.94 313.67,-23.94">
        <param key="height" value="18.7"/>
    </poly>
    <poly id="cs2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="342.30,-9.76 352.85,-9.76 352.85,-24.75 342.30,-24.75">
        <param key="height" value="23.0"/>
    </poly>
    <poly id="cs3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="356.95,-10.43 373.65,-10.43 373.65,-22.56 356.95,-22.56">
        <param key="height" value="23.3"/>
    </poly>
    <poly id="cs4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="382.48,-9.90 391.97,-9.90 391.97,-16.65 401.77,-16.65 401.77,-23.95 382.48,-23.95">
        <param key="height" value="11.5"/>
    </poly>
    <poly id="cs5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="406.00,-11.59 428.10,-11.59 428.10,-22.32 406.00,-22.32">
        <param key="height" value="14.9"/>
    </poly>
    <poi id="tn0" type="tree" color="0.1,0.5,0.1" x="140.64" y="16.56"/>
    <poi id="tn1" type="tree" color="0.1,0.5,0.1" x="199.51" y="12.11"/>
    <poi id="tn2" type="tree" color="0.1,0.5,0.1" x="243.27" y="14.25"/>
    <poi id="ts0" type="tree" color="0.1,0.5,0.1" x="138.64" y="-16.93"/>
    <poi id="ts1" type="tree" color="0.1,0.5,0.1" x="179.96" y="-12.91"/>
    <poi id="ts2" type="tree" color="0.1,0.5,0.1" x="220.85" y="-12.89"/>
    <poi id="ts3" type="tree" color="0.1,0.5,0.1" x="262.77" y="-15.96"/>
</additional>
