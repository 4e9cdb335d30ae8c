<?xml version="1.0" encoding="UTF-8"?>
<!-- Source polygons and POIs (SUMO additional file); edit freely. The rich calibration
     stretch: a wide street, facades 18-20 m from the road centre (behind parking and a
     sidewalk), lamps at 7.6 m. calib_rich_near.poly.xml has the same buildings 8 m closer. -->
<additional>
    <poly id="bn0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="-19.49,17.87 -2.50,17.87 -2.50,31.48 -19.49,31.48">
        <param key="height" value="9.5"/>
    </poly>
    <poly id="bn1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="0.93,18.42 12.74,18.42 12.74,34.11 0.93,34.11">
        <param key="height" value="19.6"/>
    </poly>
    <poly id="bn2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="19.72,19.18 33.57,19.18 33.57,30.00 19.72,30.00">
        <param key="height" value="22.4"/>
    </poly>
    <poly id="bn3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="41.48,18.88 59.16,18.88 59.16,34.77 41.48,34.77">
        <param key="height" value="12.5"/>
    </poly>
    <poly id="bn4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="64.28,19.67 73.30,19.67 73.30,24.87 82.56,24.87 82.56,31.08 64.28,31.08">
        <param key="height" value="22.6"/>
    </poly>
    <poly id="bn5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="86.06,19.18 99.14,19.18 99.14,24.76 108.61,24.76 108.61,31.76 86.06,31.76">
        <param key="height" value="11.5"/>
    </poly>
    <poly id="bn6" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="111.80,19.77 124.62,19.77 124.62,31.84 111.80,31.84">
        <param key="height" value="17.0"/>
    </poly>
    <poly id="bn7" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="129.65,18.65 139.89,18.65 139.89,29.61 129.65,29.61">
        <param key="height" value="25.9"/>
    </poly>
    <poly id="bn8" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="143.22,18.27 153.69,18.27 153.69,33.35 143.22,33.35">
        <param key="height" value="19.0"/>
    </poly>
    <poly id="bn9" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="157.23,18.67 164.03,18.67 164.03,23.12 169.65,23.12 169.65,28.81 157.23,28.81">
        <param key="height" value="23.3"/>
    </poly>
    <poly id="bn10" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="173.02,19.51 180.71,19.51 180.71,25.72 191.39,25.72 191.39,34.89 173.02,34.89">
        <param key="height" value="9.5"/>
    </poly>
    <poly id="bn11" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="196.15,18.04 216.33,18.04 216.33,31.00 196.15,31.00">
        <param key="height" value="23.5"/>
    </poly>
    <poly id="bn12" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="220.88,18.59 244.58,18.59 244.58,34.24 220.88,34.24">
        <param key="height" value="14.8"/>
    </poly>
    <poly id="bn13" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="252.06,18.11 262.62,18.11 262.62,28.52 252.06,28.52">
        <param key="height" value="15.9"/>
    </poly>
    <poly id="bn14" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="270.07,19.45 287.71,19.45 287.71,33.42 270.07,33.42">
        <param key="height" value="20.8"/>
    </poly>
    <poly id="bn15" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="291.61,19.47 300.00,19.47 300.00,30.33 291.61,30.33">
        <param key="height" value="16.5"/>
    </poly>
    <poi id="ln0" type="lamp" color="0.3,0.3,0.3" x="10.00" y="7.60"/>
    <poi id="ln1" type="lamp" color="0.3,0.3,0.3" x="40.00" y="7.60"/>
    <poi id="ln2" type="lamp" color="0.3,0.3,0.3" x="70.00" y="7.60"/>
    <poi id="ln3" type="lamp" color="0.3,0.3,0.3" x="100.00" y="7.60"/>
    <poi id="ln4" type="lamp" color="0.3,0.3,0.3" x="130.00" y="7.60"/>
    <poi id="ln5" type="lamp" color="0.3,0.3,0.3" x="160.00" y="7.60"/>
    <poi id="ln6" type="lamp" color="0.3,0.3,0.3" x="190.00" y="7.60"/>
    <poi id="ln7" type="lamp" color="0.3,0.3,0.3" x="220.00" y="7.60"/>
    <poi id="ln8" type="lamp" color="0.3,0.3,0.3" x="250.00" y="7.60"/>
    <poi id="ls0" type="lamp" color="0.3,0.3,0.3" x="25.00" y="-7.60"/>
    <poi id="ls1" type="lamp" color="0.3,0.3,0.3" x="55.00" y="-7.60"/>
    <poi id="ls2" type="lamp" color="0.3,0.3,0.3" x="85.00" y="-7.60"/>
    <poi id="ls3" type="lamp" color="0.3,0.3,0.3" x="115.00" y="-7.60"/>
    <poi id="ls4" type="lamp" color="0.3,0.3,0.3" x="145.00" y="-7.60"/>
    <poi id="ls5" type="lamp" color="0.3,0.3,0.3" x="175.00" y="-7.60"/>
    <poi id="ls6" type="lamp" color="0.3,0.3,0.3" x="205.00" y="-7.60"/>
    <poi id="ls7" type="lamp" color="0.3,0.3,0.3" x="235.00" y="-7.60"/>
    <poi id="ls8" type="lamp" color="0.3,0.3,0.3" x="265.00" y="-7.60"/>
</additional>
