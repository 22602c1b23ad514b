<?xml version="1.0" encoding="UTF-8"?>
<!-- Test net "crest": a straight two-way road along +x from x = 0 to 600 m over a 7 m crest,
     z = 7 − 7·((x − 300)/300)² (grade ±4.7 % at the ends, vertical radius 6.4 km), given as edge shapes with z in
     20 m steps (generated once with Python). Eastbound "east", westbound "west", one lane of 3.5 m each. -->
<nodes>
    <node id="a" x="0" y="0" z="0" type="priority"/>
    <node id="b" x="600" y="0" z="0" type="priority"/>
</nodes>
