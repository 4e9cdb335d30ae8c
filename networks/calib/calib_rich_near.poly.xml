<?xml version="1.0" encoding="UTF-8"?>
<!-- Source polygons and POIs (SUMO additional file); edit freely. The rich stretch with
     its facades 10-12 m from the road centre (calib_rich.poly.xml: the same 8 m farther). -->
<additional>
    <poly id="bn0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="-19.49,9.87 -2.50,9.87 -2.50,23.48 -19.49,23.48">
        <param key="height" value="9.5"/>
    </poly>
    <poly id="bn1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="0.93,10.42 12.74,10.42 12.74,26.11 0.93,26.11">
        <param key="height" value="19.6"/>
    </poly>
    <poly id="bn2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="19.72,11.18 33.57,11.18 33.57,22.00 19.72,22.00">
        <param key="height" value="22.4"/>
    </poly>
    <poly id="bn3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="41.48,10.88 59.16,10.88 59.16,26.77 41.48,26.77">
        <param key="height" value="12.5"/>
    </poly>
    <poly id="bn4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="64.28,11.67 73.30,11.67 73.30,16.87 82.56,16.87 82.56,23.08 64.28,23.08">
        <param key="height" value="22.6"/>
    </poly>
    <poly id="bn5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="86.06,11.18 99.14,11.18 99.14,16.76 108.61,16.76 108.61,23.76 86.06,23.76">
        <param key="height" value="11.5"/>
    </poly>
    <poly id="bn6" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="111.80,11.77 124.62,11.77 124.62,23.84 111.80,23.84">
        <param key="height" value="17.0"/>
    </poly>
    <poly id="bn7" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="129.65,10.65 139.89,10.65 139.89,21.61 129.65,21.61">
        <param key="height" value="25.9"/>
    </poly>
    <poly id="bn8" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="143.22,10.27 153.69,10.27 153.69,25.35 143.22,25.35">
        <param key="height" value="19.0"/>
    </poly>
    <poly id="bn9" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="157.23,10.67 164.03,10.67 164.03,15.12 169.65,15.12 169.65,20.81 157.23,20.81">
        <param key="height" value="23.3"/>
    </poly>
    <poly id="bn10" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="173.02,11.51 180.71,11.51 180.71,17.72 191.39,17.72 191.39,26.89 173.02,26.89">
        <param key="height" value="9.5"/>
    </poly>
    <poly id="bn11" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="196.15,10.04 216.33,10.04 216.33,23.00 196.15,23.00">
        <param key="height" value="23.5"/>
    </poly>
    <poly id="bn12" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="220.88,10.59 244.58,10.59 244.58,26.24 220.88,26.24">
        <param key="height" value="14.8"/>
    </poly>
    <poly id="bn13" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="252.06,10.11 262.62,10.11 262.62,20.52 252.06,20.52">
        <param key="height" value="15.9"/>
    </poly>
    <poly id="bn14" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="270.07,11.45 287.71,11.45 287.71,25.42 270.07,25.42">
        <param key="height" value="20.8"/>
    </poly>
    <poly id="bn15" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="291.61,11.47 300.00,11.47 300.00,22.33 291.61,22.33">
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
