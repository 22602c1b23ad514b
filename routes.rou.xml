<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-22 08:09:00.240270 by randomTrips.py UNKNOWN
<configuration>
    <begin value="0"/>
    <end value="210"/>
    <fringe-factor value="10"/>
    <net-file value="/tmp/own2/spider.net.xml"/>
    <period value="6.0"/>
    <trip-attributes value="departLane=&quot;best&quot; departSpeed=&quot;max&quot;"/>
    <output-trip-file value="/tmp/own2/spider_scd/scenario/spider.trips.xml"/>
    <prefix value="bg"/>
    <validate value="True"/>
    <vehicle-class value="passenger"/>
</configuration>
-->

<!-- generated on 2026-12-22 08:09:00 by Eclipse SUMO duarouter Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/duarouterConfiguration.xsd">

    <input>
        <net-file value="/tmp/own2/spider.net.xml"/>
        <route-files value="/tmp/own2/spider_scd/scenario/spider.trips.xml"/>
    </input>

    <output>
        <output-file value="routes.rou.xml"/>
        <alternatives-output value="NUL"/>
    </output>

    <time>
        <begin value="0"/>
        <end value="210"/>
    </time>

    <report>
        <no-warnings value="true"/>
        <ignore-errors value="true"/>
        <no-step-log value="true"/>
    </report>

</configuration>
-->

<routes xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/routes_file.xsd">
    <vType id="bg_passenger" vClass="passenger"/>
    <vehicle id="bg0" type="bg_passenger" depart="0.00" departLane="best" departSpeed="max">
        <route edges="D3E3 E3E2 E2D2 D2C2 C2B2 B2B1 B1C1"/>
    </vehicle>
    <vehicle id="bg1" type="bg_passenger" depart="6.00" departLane="best" departSpeed="max">
        <route edges="C2C1 C1B1"/>
    </vehicle>
    <vehicle id="bg2" type="bg_passenger" depart="12.00" departLane="best" departSpeed="max">
        <route edges="D5E5 E5E4 E4D4 D4D5"/>
    </vehicle>
    <vehicle id="bg3" type="bg_passenger" depart="18.00" departLane="best" departSpeed="max">
        <route edges="E3E4 E4D4 D4C4 C4C3 C3B3 B3B4"/>
    </vehicle>
    <vehicle id="bg4" type="bg_passenger" depart="24.00" departLane="best" departSpeed="max">
        <route edges="C5C4 C4B4 B4B3 B3B2 B2B1 B1C1"/>
    </vehicle>
    <vehicle id="bg5" type="bg_passenger" depart="30.00" departLane="best" departSpeed="max">
        <route edges="C1B1 B1B2 B2C2 C2D2 D2D1 D1C1"/>
    </vehicle>
    <vehicle id="bg6" type="bg_passenger" depart="36.00" departLane="best" departSpeed="max">
        <route edges="B1C1 C1C6 C6B6 B6B5"/>
    </vehicle>
    <vehicle id="bg7" type="bg_passenger" depart="42.00" departLane="best" departSpeed="max">
        <route edges="D4C4 C4B4 B4B3 B3B2 B2B1 B1C1 C1D1 D1E1"/>
    </vehicle>
    <vehicle id="bg8" type="bg_passenger" depart="48.00" departLane="best" departSpeed="max">
        <route edges="C1B1 B1B2 B2C2 C2D2 D2E2"/>
    </vehicle>
    <vehicle id="bg9" type="bg_passenger" depart="54.00" departLane="best" departSpeed="max">
        <route edges="E1E2 E2D2 D2C2 C2C1 C1B1 B1B2"/>
    </vehicle>
    <vehicle id="bg10" type="bg_passenger" depart="60.00" departLane="best" departSpeed="max">
        <route edges="E1E2 E2D2 D2D3 D3D4 D4D5 D5C5"/>
    </vehicle>
    <vehicle id="bg11" type="bg_passenger" depart="66.00" departLane="best" departSpeed="max">
        <route edges="C3C4 C4B4 B4B5 B5B6"/>
    </vehicle>
    <vehicle id="bg12" type="bg_passenger" depart="72.00" departLane="best" departSpeed="max">
        <route edges="E5E6 E6D6 D6C6 C6B6 B6B5 B5B4 B4B3 B3C3 C3C4"/>
    </vehicle>
    <vehicle id="bg13" type="bg_passenger" depart="78.00" departLane="best" departSpeed="max">
        <route edges="B3B4 B4B5 B5B6 B6B1 B1B2 B2B3 B3C3"/>
    </vehicle>
    <vehicle id="bg14" type="bg_passenger" depart="84.00" departLane="best" departSpeed="max">
        <route edges="E2E3 E3D3 D3C3"/>
    </vehicle>
    <vehicle id="bg15" type="bg_passenger" depart="90.00" departLane="best" departSpeed="max">
        <route edges="E1E2 E2D2 D2C2 C2B2 B2B3 B3B4 B4B5 B5C5 C5D5 D5E5"/>
    </vehicle>
    <vehicle id="bg16" type="bg_passenger" depart="96.00" departLane="best" departSpeed="max">
        <route edges="D1E1 E1E6 E6D6"/>
    </vehicle>
    <vehicle id="bg17" type="bg_passenger" depart="102.00" departLane="best" departSpeed="max">
        <route edges="C4C3 C3D3 D3D2 D2C2"/>
    </vehicle>
    <vehicle id="bg18" type="bg_passenger" depart="108.00" departLane="best" departSpeed="max">
        <route edges="E2D2 D2C2 C2C3 C3D3 D3D2"/>
    </vehicle>
    <vehicle id="bg19" type="bg_passenger" depart="114.00" departLane="best" departSpeed="max">
        <route edges="E3D3 D3C3 C3C2 C2D2 D2D3"/>
    </vehicle>
    <vehicle id="bg20" type="bg_passenger" depart="120.00" departLane="best" departSpeed="max">
        <route edges="D5D4 D4C4 C4B4 B4B3 B3B2 B2B1"/>
    </vehicle>
    <vehicle id="bg21" type="bg_passenger" depart="126.00" departLane="best" departSpeed="max">
        <route edges="C1C2 C2C3"/>
    </vehicle>
    <vehicle id="bg22" type="bg_passenger" depart="132.00" departLane="best" departSpeed="max">
        <route edges="B3B2 B2B1 B1C1 C1C2"/>
    </vehicle>
    <vehicle id="bg23" type="bg_passenger" depart="138.00" departLane="best" departSpeed="max">
        <route edges="B3C3 C3C2 C2C1"/>
    </vehicle>
    <vehicle id="bg24" type="bg_passenger" depart="144.00" departLane="best" departSpeed="max">
        <route edges="D3E3 E3E4 E4D4 D4C4 C4B4"/>
    </vehicle>
    <vehicle id="bg25" type="bg_passenger" depart="150.00" departLane="best" departSpeed="max">
        <route edges="C4C3 C3B3 B3B4 B4B5 B5B6 B6C6"/>
    </vehicle>
    <vehicle id="bg26" type="bg_passenger" depart="156.00" departLane="best" departSpeed="max">
        <route edges="C2B2 B2B1 B1B6 B6C6 C6D6 D6E6 E6E5 E5D5"/>
    </vehicle>
    <vehicle id="bg27" type="bg_passenger" depart="162.00" departLane="best" departSpeed="max">
        <route edges="D4C4 C4C3 C3D3 D3D2"/>
    </vehicle>
    <vehicle id="bg28" type="bg_passenger" depart="168.00" departLane="best" departSpeed="max">
        <route edges="B5C5 C5D5 D5E5"/>
    </vehicle>
    <vehicle id="bg29" type="bg_passenger" depart="174.00" departLane="best" departSpeed="max">
        <route edges="B5B6 B6C6 C6C5 C5C4 C4C3"/>
    </vehicle>
    <vehicle id="bg30" type="bg_passenger" depart="180.00" departLane="best" departSpeed="max">
        <route edges="E6E5 E5D5 D5D4 D4D3 D3E3"/>
    </vehicle>
    <vehicle id="bg31" type="bg_passenger" depart="186.00" departLane="best" departSpeed="max">
        <route edges="D2C2 C2B2 B2B3 B3B4 B4C4 C4D4 D4E4"/>
    </vehicle>
    <vehicle id="bg32" type="bg_passenger" depart="192.00" departLane="best" departSpeed="max">
        <route edges="E2E1 E1D1 D1D6 D6E6"/>
    </vehicle>
    <vehicle id="bg33" type="bg_passenger" depart="198.00" departLane="best" departSpeed="max">
        <route edges="C1C2 C2B2 B2B1 B1C1"/>
    </vehicle>
    <vehicle id="bg34" type="bg_passenger" depart="204.00" departLane="best" departSpeed="max">
        <route edges="C3B3 B3B2 B2B1 B1C1 C1C2 C2B2"/>
    </vehicle>
</routes>
