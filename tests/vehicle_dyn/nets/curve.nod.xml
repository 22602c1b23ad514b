<?xml version="1.0" encoding="UTF-8"?>
<!-- Test net "curve": a left-hand quarter circle of radius 150 m around (0, 150), from (0, 0) heading east to
     (150, 150) heading north: edge "arc", 2 lanes of 3.5 m, spreadType center, so the lane boundaries are circles of
     radius 153.5 (right edge), 150 (between the lanes) and 146.5 m (left edge). -->
<nodes>
    <node id="a" x="0" y="0" type="priority"/>
    <node id="b" x="150" y="150" type="priority"/>
</nodes>
