<?xml version="1.0" encoding="UTF-8"?>
<!-- Source polygons and POIs (SUMO additional file); edit freely. -->
<additional>
    <poly id="bl0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="-6.23,10.24 8.81,10.24 8.81,24.94 -6.23,24.94">
        <param key="height" value="19.1"/>
    </poly>
    <poly id="bl1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="17.02,11.51 32.12,11.51 32.12,27.35 17.02,27.35">
        <param key="height" value="12.8"/>
    </poly>
    <poly id="bl2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="37.95,10.48 48.38,10.48 48.38,25.84 37.95,25.84">
        <param key="height" value="18.8"/>
    </poly>
    <poly id="bl3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="55.29,9.64 63.73,9.64 63.73,16.99 70.15,16.99 70.15,22.68 55.29,22.68">
        <param key="height" value="15.3"/>
    </poly>
    <poly id="bl4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="77.15,10.11 93.74,10.11 93.74,25.93 77.15,25.93">
        <param key="height" value="23.3"/>
    </poly>
    <poly id="bl5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="102.48,10.79 123.47,10.79 123.47,23.01 102.48,23.01">
        <param key="height" value="17.0"/>
    </poly>
    <poly id="br0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="136.59,-10.07 143.48,-10.07 143.48,-14.75 153.06,-14.75 153.06,-20.63 136.59,-20.63">
        <param key="height" value="17.4"/>
    </poly>
    <poly id="br1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="160.26,-11.92 172.76,-11.92 172.76,-25.33 160.26,-25.33">
        <param key="height" value="19.2"/>
    </poly>
    <poly id="br2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="180.41,-9.62 190.90,-9.62 190.90,-23.49 180.41,-23.49">
        <param key="height" value="25.7"/>
    </poly>
    <poly id="br3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="194.83,-9.84 214.29,-9.84 214.29,-19.99 194.83,-19.99">
        <param key="height" value="10.0"/>
    </poly>
    <poly id="br4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="221.99,-10.82 241.25,-10.82 241.25,-24.72 221.99,-24.72">
        <param key="height" value="14.0"/>
    </poly>
    <poly id="br5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="249.96,-11.81 266.32,-11.81 266.32,-26.30 249.96,-26.30">
        <param key="height" value="15.1"/>
    </poly>
    <poly id="br6" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="275.27,-10.77 288.45,-10.77 288.45,-26.00 275.27,-26.00">
        <param key="height" value="17.1"/>
    </poly>
    <poly id="br7" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="292.00,-11.35 300.57,-11.35 300.57,-18.62 310.00,-18.62 310.00,-24.97 292.00,-24.97">
        <param key="height" value="10.8"/>
    </poly>
    <poi id="tl0" type="tree" color="0.1,0.5,0.1" x="136.62" y="12.49"/>
    <poi id="tl1" type="tree" color="0.1,0.5,0.1" x="167.13" y="11.53"/>
    <poi id="tl2" type="tree" color="0.1,0.5,0.1" x="194.57" y="10.74"/>
    <poi id="tl3" type="tree" color="0.1,0.5,0.1" x="234.47" y="12.42"/>
    <poi id="tl4" type="tree" color="0.1,0.5,0.1" x="268.28" y="13.12"/>
    <poi id="tl5" type="tree" color="0.1,0.5,0.1" x="299.03" y="10.62"/>
    <poi id="tr0" type="tree" color="0.1,0.5,0.1" x="10.12" y="-11.61"/>
    <poi id="tr1" type="tree" color="0.1,0.5,0.1" x="36.44" y="-11.68"/>
    <poi id="tr2" type="tree" color="0.1,0.5,0.1" x="62.22" y="-13.61"/>
    <poi id="tr3" type="tree" color="0.1,0.5,0.1" x="92.84" y="-12.86"/>
    <poi id="tr4" type="tree" color="0.1,0.5,0.1" x="126.67" y="-11.76"/>
    <poi id="ln0" type="lamp" color="0.3,0.3,0.3" x="10.00" y="7.60"/>
    <poi id="ln1" type="lamp" color="0.3,0.3,0.3" x="45.00" y="7.60"/>
    <poi id="ln2" type="lamp" color="0.3,0.3,0.3" x="80.00" y="7.60"/>
    <poi id="ln3" type="lamp" color="0.3,0.3,0.3" x="115.00" y="7.60"/>
    <poi id="ln4" type="lamp" color="0.3,0.3,0.3" x="150.00" y="7.60"/>
    <poi id="ln5" type="lamp" color="0.3,0.3,0.3" x="185.00" y="7.60"/>
    <poi id="ln6" type="lamp" color="0.3,0.3,0.3" x="220.00" y="7.60"/>
    <poi id="ln7" type="lamp" color="0.3,0.3,0.3" x="255.00" y="7.60"/>
    <poi id="ln8" type="lamp" color="0.3,0.3,0.3" x="290.00" y="7.60"/>
    <poi id="ls0" type="lamp" color="0.3,0.3,0.3" x="27.00" y="-7.60"/>
    <poi id="ls1" type="lamp" color="0.3,0.3,0.3" x="62.00" y="-7.60"/>
    <poi id="ls2" type="lamp" color="0.3,0.3,0.3" x="97.00" y="-7.60"/>
    <poi id="ls3" type="lamp" color="0.3,0.3,0.3" x="132.00" y="-7.60"/>
    <poi id="ls4" type="lamp" color="0.3,0.3,0.3" x="167.00" y="-7.60"/>
    <poi id="ls5" type="lamp" color="0.3,0.3,0.3" x="202.00" y="-7.60"/>
    <poi id="ls6" type="lamp" color="0.3,0.3,0.3" x="237.00" y="-7.60"/>
    <poi id="ls7" type="lamp" color="0.3,0.3,0.3" x="272.00" y="-7.60"/>
</additional>
