<?xml version="1.0" encoding="UTF-8"?>
<!-- Source polygons and POIs (SUMO additional file); edit freely. -->
<additional>
    <poly id="bn0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="-9.66,9.74 3.66,9.74 3.66,24.54 -9.66,24.54">
        <param key="height" value="18.9"/>
    </poly>
    <poly id="bn1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="9.53,10.48 21.77,10.48 21.77,24.89 9.53,24.89">
        <param key="height" value="10.9"/>
    </poly>
    <poly id="bn2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="27.35,10.21 45.57,10.21 45.57,24.64 27.35,24.64">
        <param key="height" value="25.3"/>
    </poly>
    <poly id="bn3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="52.74,10.25 66.84,10.25 66.84,20.25 52.74,20.25">
        <param key="height" value="25.5"/>
    </poly>
    <poly id="bn4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="75.19,9.58 93.39,9.58 93.39,22.40 75.19,22.40">
        <param key="height" value="22.1"/>
    </poly>
    <poly id="bn5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="98.63,10.02 109.90,10.02 109.90,23.98 98.63,23.98">
        <param key="height" value="24.8"/>
    </poly>
    <poly id="bn6" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="114.69,11.57 135.08,11.57 135.08,25.91 114.69,25.91">
        <param key="height" value="12.7"/>
    </poly>
    <poly id="bn7" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="142.17,11.70 154.42,11.70 154.42,17.72 163.65,17.72 163.65,24.27 142.17,24.27">
        <param key="height" value="21.9"/>
    </poly>
    <poly id="bn8" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="169.53,11.68 175.71,11.68 175.71,18.49 181.58,18.49 181.58,25.87 169.53,25.87">
        <param key="height" value="14.0"/>
    </poly>
    <poly id="bn9" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="188.26,11.38 201.01,11.38 201.01,22.46 188.26,22.46">
        <param key="height" value="21.7"/>
    </poly>
    <poly id="bn10" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="209.54,11.91 222.42,11.91 222.42,27.02 209.54,27.02">
        <param key="height" value="11.9"/>
    </poly>
    <poly id="bn11" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="229.06,9.64 252.65,9.64 252.65,24.36 229.06,24.36">
        <param key="height" value="22.4"/>
    </poly>
    <poly id="bn12" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="256.16,9.82 262.49,9.82 262.49,16.25 268.87,16.25 268.87,21.10 256.16,21.10">
        <param key="height" value="23.6"/>
    </poly>
    <poly id="bn13" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="277.66,11.26 288.33,11.26 288.33,16.61 297.57,16.61 297.57,22.55 277.66,22.55">
        <param key="height" value="18.3"/>
    </poly>
    <poly id="bn14" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="304.11,10.89 313.78,10.89 313.78,16.84 323.48,16.84 323.48,24.90 304.11,24.90">
        <param key="height" value="17.9"/>
    </poly>
    <poly id="bs0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="140.82,-20.27 153.27,-20.27 153.27,-32.61 140.82,-32.61">
        <param key="height" value="7.5"/>
    </poly>
    <poly id="bs1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="183.50,-19.37 193.59,-19.37 193.59,-32.25 183.50,-32.25">
        <param key="height" value="6.4"/>
    </poly>
    <poi id="ts0" type="tree" color="0.1,0.5,0.1" x="10.41" y="-13.76"/>
    <poi id="ts1" type="tree" color="0.1,0.5,0.1" x="36.20" y="-12.85"/>
    <poi id="ts2" type="tree" color="0.1,0.5,0.1" x="61.59" y="-13.19"/>
    <poi id="ts3" type="tree" color="0.1,0.5,0.1" x="79.14" y="-11.67"/>
    <poi id="ts4" type="tree" color="0.1,0.5,0.1" x="97.94" y="-10.68"/>
    <poi id="ts5" type="tree" color="0.1,0.5,0.1" x="119.94" y="-10.93"/>
    <poi id="ts6" type="tree" color="0.1,0.5,0.1" x="142.60" y="-12.12"/>
    <poi id="ts7" type="tree" color="0.1,0.5,0.1" x="158.06" y="-11.49"/>
    <poi id="ts8" type="tree" color="0.1,0.5,0.1" x="177.52" y="-12.68"/>
    <poi id="ts9" type="tree" color="0.1,0.5,0.1" x="192.76" y="-10.26"/>
    <poi id="ts10" type="tree" color="0.1,0.5,0.1" x="213.93" y="-11.32"/>
    <poi id="ts11" type="tree" color="0.1,0.5,0.1" x="237.25" y="-11.00"/>
    <poi id="ts12" type="tree" color="0.1,0.5,0.1" x="254.01" y="-13.69"/>
    <poi id="ts13" type="tree" color="0.1,0.5,0.1" x="271.42" y="-10.16"/>
    <poi id="ts14" type="tree" color="0.1,0.5,0.1" x="289.34" y="-11.03"/>
    <poi id="ts15" type="tree" color="0.1,0.5,0.1" x="306.49" y="-11.91"/>
    <poi id="ln0" type="lamp" color="0.3,0.3,0.3" x="15.00" y="7.60"/>
    <poi id="ln1" type="lamp" color="0.3,0.3,0.3" x="50.00" y="7.60"/>
    <poi id="ln2" type="lamp" color="0.3,0.3,0.3" x="85.00" y="7.60"/>
    <poi id="ln3" type="lamp" color="0.3,0.3,0.3" x="120.00" y="7.60"/>
    <poi id="ln4" type="lamp" color="0.3,0.3,0.3" x="155.00" y="7.60"/>
    <poi id="ln5" type="lamp" color="0.3,0.3,0.3" x="190.00" y="7.60"/>
    <poi id="ln6" type="lamp" color="0.3,0.3,0.3" x="225.00" y="7.60"/>
    <poi id="ln7" type="lamp" color="0.3,0.3,0.3" x="260.00" y="7.60"/>
    <poi id="ln8" type="lamp" color="0.3,0.3,0.3" x="295.00" y="7.60"/>
    <poi id="ls0" type="lamp" color="0.3,0.3,0.3" x="32.00" y="-7.60"/>
    <poi id="ls1" type="lamp" color="0.3,0.3,0.3" x="67.00" y="-7.60"/>
    <poi id="ls2" type="lamp" color="0.3,0.3,0.3" x="102.00" y="-7.60"/>
    <poi id="ls3" type="lamp" color="0.3,0.3,0.3" x="137.00" y="-7.60"/>
    <poi id="ls4" type="lamp" color="0.3,0.3,0.3" x="172.00" y="-7.60"/>
    <poi id="ls5" type="lamp" color="0.3,0.3,0.3" x="207.00" y="-7.60"/>
    <poi id="ls6" type="lamp" color="0.3,0.3,0.3" x="242.00" y="-7.60"/>
    <poi id="ls7" type="lamp" color="0.3,0.3,0.3" x="277.00" y="-7.60"/>
    <poi id="ls8" type="lamp" color="0.3,0.3,0.3" x="312.00" y="-7.60"/>
</additional>
