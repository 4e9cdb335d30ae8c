<?xml version="1.0" encoding="UTF-8"?>
<!-- polyconvert's OSM typemap for ladfn_sumo's world (tools/import_osm.py): the SUMO
     polygon/POI type each OSM tag becomes, in the words the world builder knows
     (ladfn_sumo/world/static.py): building*, forest/park/wood/scrub (trees inside),
     POIs with tree or lamp/pole/sign. With - -all-attributes the OSM tags (height,
     building:levels) stay on each polygon as params. -->
<polygonTypes>
    <polygonType id="building"              name="building"            color="1.0,.90,.90" layer="-1"/>
    <polygonType id="landuse.forest"        name="forest"              color=".55,.77,.42" layer="-3"/>
    <polygonType id="natural.wood"          name="wood"                color=".55,.77,.42" layer="-3"/>
    <polygonType id="natural.scrub"         name="scrub"               color=".55,.77,.42" layer="-3"/>
    <polygonType id="leisure.park"          name="park"                color=".81,.96,.79" layer="-3"/>
    <polygonType id="landuse.grass"         name="grass"               color=".81,.96,.79" layer="-4"/>
    <polygonType id="natural.tree"          name="natural.tree"        color=".30,.60,.30" layer="1"/>
    <polygonType id="highway.street_lamp"   name="highway.street_lamp" color=".50,.50,.50" layer="1"/>
    <polygonType id="highway"               discard="true"/>
    <polygonType id="traffic_sign"          name="traffic_sign"        color=".80,.20,.20" layer="1"/>
</polygonTypes>
