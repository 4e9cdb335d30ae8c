<?xml version="1.0" encoding="UTF-8"?>
<!-- Source polygons and POIs (SUMO additional file); edit freely. -->
<additional>
    <poly id="bn0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="-7.45,12.29 6.32,12.29 6.32,17.67 16.43,17.67 16.43,22.87 -7.45,22.87">
        <param key="height" value="17.6"/>
    </poly>
    <poly id="bn1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="23.11,11.80 29.62,11.80 29.62,18.50 37.10,18.50 37.10,25.13 23.11,25.13">
        <param key="height" value="21.5"/>
    </poly>
    <poly id="bn2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="42.84,13.14 59.76,13.14 59.76,26.75 42.84,26.75">
        <param key="height" value="22.4"/>
    </poly>
    <poly id="bn3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="67.57,13.11 82.89,13.11 82.89,25.22 67.57,25.22">
        <param key="height" value="12.7"/>
    </poly>
    <poly id="bn4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="88.15,12.83 107.10,12.83 107.10,24.92 88.15,24.92">
        <param key="height" value="20.5"/>
    </poly>
    <poly id="bn5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="113.95,11.86 123.59,11.86 123.59,17.07 132.81,17.07 132.81,23.88 113.95,23.88">
        <param key="height" value="20.2"/>
    </poly>
    <poly id="bn6" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="139.37,11.69 151.19,11.69 151.19,19.44 161.41,19.44 161.41,26.82 139.37,26.82">
        <param key="height" value="14.4"/>
    </poly>
    <poly id="bm0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="242.90,13.37 248.72,13.37 248.72,22.38 256.47,22.38 256.47,28.88 242.90,28.88">
        <param key="height" value="19.4"/>
    </poly>
    <poly id="bm1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="260.04,11.99 280.36,11.99 280.36,22.06 260.04,22.06">
        <param key="height" value="13.4"/>
    </poly>
    <poly id="bm2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="285.23,13.47 298.25,13.47 298.25,23.60 285.23,23.60">
        <param key="height" value="14.0"/>
    </poly>
    <poly id="bm3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="301.45,11.79 312.66,11.79 312.66,23.37 301.45,23.37">
        <param key="height" value="22.1"/>
    </poly>
    <poly id="bm4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="321.61,12.77 334.02,12.77 334.02,18.36 344.97,18.36 344.97,26.50 321.61,26.50">
        <param key="height" value="12.6"/>
    </poly>
    <poly id="bm5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="352.38,11.51 374.88,11.51 374.88,26.34 352.38,26.34">
        <param key="height" value="13.2"/>
    </poly>
    <poly id="bm6" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="380.63,13.79 401.06,13.79 401.06,29.46 380.63,29.46">
        <param key="height" value="13.4"/>
    </poly>
    <poly id="bm7" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="407.81,13.55 428.79,13.55 428.79,26.83 407.81,26.83">
        <param key="height" value="20.6"/>
    </poly>
    <poly id="bm8" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="434.21,11.36 444.51,11.36 444.51,24.05 434.21,24.05">
        <param key="height" value="23.8"/>
    </poly>
    <poly id="bm9" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="449.25,12.93 458.13,12.93 458.13,19.33 469.61,19.33 469.61,25.66 449.25,25.66">
        <param key="height" value="22.0"/>
    </poly>
    <poly id="bm10" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="477.30,13.74 490.00,13.74 490.00,27.64 477.30,27.64">
        <param key="height" value="16.3"/>
    </poly>
    <poly id="wood1" type="forest" color="0.2,0.6,0.2" fill="1" layer="0" shape="20.00,-11.50 160.00,-11.50 160.00,-30.00 20.00,-30.00"/>
    <poly id="wood2" type="forest" color="0.2,0.6,0.2" fill="1" layer="0" shape="300.00,-11.50 470.00,-11.50 470.00,-28.00 300.00,-28.00"/>
    <poi id="ts0" type="tree" color="0.1,0.5,0.1" x="176.93" y="-14.20"/>
    <poi id="ts1" type="tree" color="0.1,0.5,0.1" x="197.37" y="-14.45"/>
    <poi id="ts2" type="tree" color="0.1,0.5,0.1" x="223.65" y="-14.36"/>
    <poi id="ts3" type="tree" color="0.1,0.5,0.1" x="246.61" y="-15.97"/>
    <poi id="ts4" type="tree" color="0.1,0.5,0.1" x="268.24" y="-15.54"/>
    <poi id="ts5" type="tree" color="0.1,0.5,0.1" x="292.82" y="-15.64"/>
    <poi id="ln0" type="lamp" color="0.3,0.3,0.3" x="12.00" y="9.40"/>
    <poi id="ln1" type="lamp" color="0.3,0.3,0.3" x="52.00" y="9.40"/>
    <poi id="ln2" type="lamp" color="0.3,0.3,0.3" x="92.00" y="9.40"/>
    <poi id="ln3" type="lamp" color="0.3,0.3,0.3" x="132.00" y="9.40"/>
    <poi id="ln4" type="lamp" color="0.3,0.3,0.3" x="172.00" y="9.40"/>
    <poi id="ln5" type="lamp" color="0.3,0.3,0.3" x="212.00" y="9.40"/>
    <poi id="ln6" type="lamp" color="0.3,0.3,0.3" x="252.00" y="9.40"/>
    <poi id="ln7" type="lamp" color="0.3,0.3,0.3" x="292.00" y="9.40"/>
    <poi id="ln8" type="lamp" color="0.3,0.3,0.3" x="332.00" y="9.40"/>
    <poi id="ln9" type="lamp" color="0.3,0.3,0.3" x="372.00" y="9.40"/>
    <poi id="ln10" type="lamp" color="0.3,0.3,0.3" x="412.00" y="9.40"/>
    <poi id="ln11" type="lamp" color="0.3,0.3,0.3" x="452.00" y="9.40"/>
</additional>
