<?xml version="1.0" encoding="UTF-8"?>
<!-- Source polygons and POIs (SUMO additional file); edit freely. The far calibration
     stretch: the rich stretch's buildings 5 m further out (facades 23-25 m from the road
     centre) and nothing nearer: no lamps, no trees. -->
<additional>
    <poly id="bn0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="-19.49,22.87 -2.50,22.87 -2.50,36.48 -19.49,36.48">
        <param key="height" value="9.5"/>
    </poly>
    <poly id="bn1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="0.93,23.42 12.74,23.42 12.74,39.11 0.93,39.11">
        <param key="height" value="19.6"/>
    </poly>
    <poly id="bn2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="19.72,24.18 33.57,24.18 33.57,35.00 19.72,35.00">
        <param key="height" value="22.4"/>
    </poly>
    <poly id="bn3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="41.48,23.88 59.16,23.88 59.16,39.77 41.48,39.77">
        <param key="height" value="12.5"/>
    </poly>
    <poly id="bn4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="64.28,24.67 73.30,24.67 73.30,29.87 82.56,29.87 82.56,36.08 64.28,36.08">
        <param key="height" value="22.6"/>
    </poly>
    <poly id="bn5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="86.06,24.18 99.14,24.18 99.14,29.76 108.61,29.76 108.61,36.76 86.06,36.76">
        <param key="height" value="11.5"/>
    </poly>
    <poly id="bn6" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="111.80,24.77 124.62,24.77 124.62,36.84 111.80,36.84">
        <param key="height" value="17.0"/>
    </poly>
    <poly id="bn7" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="129.65,23.65 139.89,23.65 139.89,34.61 129.65,34.61">
        <param key="height" value="25.9"/>
    </poly>
    <poly id="bn8" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="143.22,23.27 153.69,23.27 153.69,38.35 143.22,38.35">
        <param key="height" value="19.0"/>
    </poly>
    <poly id="bn9" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="157.23,23.67 164.03,23.67 164.03,28.12 169.65,28.12 169.65,33.81 157.23,33.81">
        <param key="height" value="23.3"/>
    </poly>
    <poly id="bn10" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="173.02,24.51 180.71,24.51 180.71,30.72 191.39,30.72 191.39,39.89 173.02,39.89">
        <param key="height" value="9.5"/>
    </poly>
    <poly id="bn11" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="196.15,23.04 216.33,23.04 216.33,36.00 196.15,36.00">
        <param key="height" value="23.5"/>
    </poly>
    <poly id="bn12" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="220.88,23.59 244.58,23.59 244.58,39.24 220.88,39.24">
        <param key="height" value="14.8"/>
    </poly>
    <poly id="bn13" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="252.06,23.11 262.62,23.11 262.62,33.52 252.06,33.52">
        <param key="height" value="15.9"/>
    </poly>
    <poly id="bn14" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="270.07,24.45 287.71,24.45 287.71,38.42 270.07,38.42">
        <param key="height" value="20.8"/>
    </poly>
    <poly id="bn15" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="291.61,24.47 300.00,24.47 300.00,35.33 291.61,35.33">
        <param key="height" value="16.5"/>
    </poly>
</additional>
