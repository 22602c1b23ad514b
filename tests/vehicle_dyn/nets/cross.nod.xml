<?xml version="1.0" encoding="UTF-8"?>
<!-- Test net "cross": a four-way priority junction c with arms 200 m long to w, e, s and n. The tests know its edges
     and turns (tests/vehicle_dyn/test_road_network.cpp). -->
<nodes>
    <node id="c" x="0" y="0" type="priority"/>
    <node id="w" x="-200" y="0" type="priority"/>
    <node id="e" x="200" y="0" type="priority"/>
    <node id="s" x="0" y="-200" type="priority"/>
    <node id="n" x="0" y="200" type="priority"/>
</nodes>
