<?xml version="1.0" encoding="UTF-8"?>
<!-- Test net "block" of the driver's route mode (tests/driver/test_driver_route.cpp): a square of two-lane roads,
     400 m a side, with a 100 m arm outwards at every corner, so that each corner is a T junction where a left turn
     leaves from the left lane and a right turn from the right one. -->
<nodes>
    <node id="sw" x="0" y="0" type="priority"/>
    <node id="se" x="400" y="0" type="priority"/>
    <node id="ne" x="400" y="400" type="priority"/>
    <node id="nw" x="0" y="400" type="priority"/>
    <node id="w0" x="-100" y="0" type="priority"/>
    <node id="s0" x="400" y="-100" type="priority"/>
    <node id="e0" x="500" y="400" type="priority"/>
    <node id="n0" x="0" y="500" type="priority"/>
</nodes>
