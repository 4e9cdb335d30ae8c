<?xml version="1.0" encoding="UTF-8"?>
<!-- Source polygons and POIs (SUMO additional file); edit freely. -->
<additional>
    <poly id="bo0" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="0.80,-8.13 16.66,-8.13 16.66,-22.25 0.80,-22.25">
        <param key="height" value="12.2"/>
    </poly>
    <poly id="bo1" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="22.44,-9.01 41.36,-9.01 41.36,-21.84 22.44,-21.84">
        <param key="height" value="21.9"/>
    </poly>
    <poly id="bo2" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="45.01,-7.65 58.47,-7.65 58.47,-21.55 45.01,-21.55">
        <param key="height" value="15.6"/>
    </poly>
    <poly id="bo3" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="67.43,-8.05 86.66,-8.05 86.66,-18.86 67.43,-18.86">
        <param key="height" value="16.3"/>
    </poly>
    <poly id="bo4" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="96.02,-7.23 107.41,-5.98 108.84,-18.96 97.44,-20.21">
        <param key="height" value="8.8"/>
    </poly>
    <poly id="bo5" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="114.49,-4.91 125.54,-2.72 127.61,-13.08 116.56,-15.28">
        <param key="height" value="15.3"/>
    </poly>
    <poly id="bo6" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="132.73,-0.90 151.45,5.45 156.24,-8.65 137.52,-15.00">
        <param key="height" value="12.1"/>
    </poly>
    <poly id="bo7" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="156.02,9.89 172.29,17.91 177.30,7.76 161.03,-0.26">
        <param key="height" value="10.0"/>
    </poly>
    <poly id="bo8" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="179.24,23.22 188.71,30.16 194.79,21.86 185.32,14.92">
        <param key="height" value="10.3"/>
    </poly>
    <poly id="bo9" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="192.47,34.93 204.22,45.23 213.82,34.28 202.08,23.97">
        <param key="height" value="12.9"/>
    </poly>
    <poly id="bo10" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="208.59,52.66 216.62,62.66 226.57,54.67 218.55,44.67">
        <param key="height" value="21.8"/>
    </poly>
    <poly id="bo11" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="220.93,67.26 231.07,82.43 240.77,75.94 230.64,60.77">
        <param key="height" value="19.2"/>
    </poly>
    <poly id="bo12" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="234.73,89.87 240.12,99.21 249.65,93.71 244.26,84.37">
        <param key="height" value="16.8"/>
    </poly>
    <poly id="bo13" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="241.47,103.96 249.85,118.47 259.79,112.73 251.41,98.22">
        <param key="height" value="12.5"/>
    </poly>
    <poly id="bo14" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="251.95,121.54 257.15,130.54 269.40,123.46 264.21,114.46">
        <param key="height" value="20.6"/>
    </poly>
    <poly id="bo15" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="261.05,136.09 270.51,152.47 281.46,146.14 272.01,129.76">
        <param key="height" value="9.6"/>
    </poly>
    <poly id="bo16" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="272.84,157.64 282.09,173.67 293.40,167.14 284.14,151.11">
        <param key="height" value="8.9"/>
    </poly>
    <poly id="bo17" type="building" color="0.55,0.55,0.6" fill="1" layer="1" shape="286.06,180.67 291.47,190.05 304.11,182.75 298.69,173.37">
        <param key="height" value="8.9"/>
    </poly>
    <poi id="ti0" type="tree" color="0.1,0.5,0.1" x="2.52" y="10.70"/>
    <poi id="ti1" type="tree" color="0.1,0.5,0.1" x="18.59" y="11.14"/>
    <poi id="ti2" type="tree" color="0.1,0.5,0.1" x="42.17" y="13.35"/>
    <poi id="ti3" type="tree" color="0.1,0.5,0.1" x="65.66" y="11.35"/>
    <poi id="ti4" type="tree" color="0.1,0.5,0.1" x="83.49" y="11.86"/>
    <poi id="ti5" type="tree" color="0.1,0.5,0.1" x="98.32" y="12.70"/>
    <poi id="ti6" type="tree" color="0.1,0.5,0.1" x="117.12" y="15.91"/>
    <poi id="ti7" type="tree" color="0.1,0.5,0.1" x="131.30" y="19.42"/>
    <poi id="ti8" type="tree" color="0.1,0.5,0.1" x="147.49" y="28.44"/>
    <poi id="ti9" type="tree" color="0.1,0.5,0.1" x="162.53" y="34.83"/>
    <poi id="ti10" type="tree" color="0.1,0.5,0.1" x="174.70" y="48.67"/>
    <poi id="ti11" type="tree" color="0.1,0.5,0.1" x="189.86" y="60.73"/>
    <poi id="ti12" type="tree" color="0.1,0.5,0.1" x="201.81" y="74.76"/>
    <poi id="ti13" type="tree" color="0.1,0.5,0.1" x="212.71" y="91.40"/>
    <poi id="ti14" type="tree" color="0.1,0.5,0.1" x="224.16" y="113.32"/>
    <poi id="ti15" type="tree" color="0.1,0.5,0.1" x="236.51" y="131.59"/>
    <poi id="ti16" type="tree" color="0.1,0.5,0.1" x="245.40" y="147.70"/>
    <poi id="ti17" type="tree" color="0.1,0.5,0.1" x="251.82" y="162.73"/>
    <poi id="ti18" type="tree" color="0.1,0.5,0.1" x="262.80" y="181.68"/>
    <poi id="ti19" type="tree" color="0.1,0.5,0.1" x="271.00" y="197.65"/>
</additional>
