<?xml version="1.0" encoding="utf-8"?>
<!-- Many lights: a furnished room lit by 400 small emitters (300 ceiling lamps, 80 wall
     lamps, 19 hanging glowing spheres, one point light) whose powers span three
     decades, most of them dim and a few bright. Next-event estimation must pick one
     light per shading point: picking in proportion to power beats picking uniformly
     by a wide margin. Written by scenes/tools/make_many_lights.py; do not edit by
     hand. Linear RGB. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="55"/>
        <string name="fov_axis" value="x"/>
        <float name="near_clip" value="0.01"/>
        <float name="far_clip" value="100"/>
        <transform name="to_world">
            <lookat origin="0, 1.4, 1.5" target="0, 1.0, -4" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="256"/>
            <integer name="height" value="256"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="plaster"><rgb name="reflectance" value="0.72, 0.68, 0.62"/></bsdf>
    <bsdf type="diffuse" id="ceiling-paint"><rgb name="reflectance" value="0.78, 0.78, 0.76"/></bsdf>
    <bsdf type="diffuse" id="blue-wall"><rgb name="reflectance" value="0.22, 0.33, 0.48"/></bsdf>
    <bsdf type="diffuse" id="floorboards"><rgb name="reflectance" value="0.42, 0.27, 0.16"/></bsdf>
    <bsdf type="diffuse" id="wood"><rgb name="reflectance" value="0.55, 0.38, 0.22"/></bsdf>
    <bsdf type="diffuse" id="green-paint"><rgb name="reflectance" value="0.18, 0.42, 0.36"/></bsdf>
    <bsdf type="diffuse" id="clay"><rgb name="reflectance" value="0.70, 0.30, 0.20"/></bsdf>
    <bsdf type="diffuse" id="lamp"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf>
    <bsdf type="roughconductor" id="brushed-metal">
        <string name="material" value="none"/>
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.2"/>
        <rgb name="specular_reflectance" value="0.85, 0.85, 0.85"/>
    </bsdf>

    <!-- the room: six walls facing inwards -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale x="2.5" y="2.9" z="1"/>
            <rotate x="1" angle="-90"/>
            <translate x="0" y="0" z="-1.1"/>
        </transform>
        <ref id="floorboards"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <scale x="2.5" y="2.9" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="2.8" z="-1.1"/>
        </transform>
        <ref id="ceiling-paint"/>
    </shape>
    <shape type="rectangle" id="back-wall">
        <transform name="to_world">
            <scale x="2.5" y="1.4" z="1"/>
            <translate x="0" y="1.4" z="-4"/>
        </transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle" id="front-wall">
        <transform name="to_world">
            <scale x="2.5" y="1.4" z="1"/>
            <rotate y="1" angle="180"/>
            <translate x="0" y="1.4" z="1.8"/>
        </transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle" id="left-wall">
        <transform name="to_world">
            <scale x="2.9" y="1.4" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.5" y="1.4" z="-1.1"/>
        </transform>
        <ref id="plaster"/>
    </shape>
    <shape type="rectangle" id="right-wall">
        <transform name="to_world">
            <scale x="2.9" y="1.4" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.5" y="1.4" z="-1.1"/>
        </transform>
        <ref id="blue-wall"/>
    </shape>
    <!-- a brushed metal panel on the back wall -->
    <shape type="rectangle" id="metal-panel">
        <transform name="to_world">
            <scale x="0.8" y="0.6" z="1"/>
            <translate x="-1.2" y="1.3" z="-3.99"/>
        </transform>
        <ref id="brushed-metal"/>
    </shape>

    <!-- furniture -->
    <shape type="cube" id="table">
        <transform name="to_world">
            <scale x="0.55" y="0.36" z="0.35"/>
            <rotate y="1" angle="12"/>
            <translate x="0.1" y="0.36" z="-2.3"/>
        </transform>
        <ref id="wood"/>
    </shape>
    <shape type="cube" id="cabinet">
        <transform name="to_world">
            <scale x="0.45" y="0.85" z="0.35"/>
            <rotate y="1" angle="-8"/>
            <translate x="1.75" y="0.85" z="-3.4"/>
        </transform>
        <ref id="green-paint"/>
    </shape>
    <shape type="cube" id="crate">
        <transform name="to_world">
            <scale x="0.28" y="0.28" z="0.28"/>
            <rotate y="1" angle="35"/>
            <translate x="1.2" y="0.28" z="-1"/>
        </transform>
        <ref id="wood"/>
    </shape>
    <shape type="sphere" id="ball">
        <point name="center" value="0.0, 0.98, -2.35"/>
        <float name="radius" value="0.26"/>
        <ref id="clay"/>
    </shape>
    <shape type="sphere" id="metal-ball">
        <point name="center" value="-1.15, 0.35, -1.3"/>
        <float name="radius" value="0.35"/>
        <ref id="brushed-metal"/>
    </shape>

    <!-- 300 ceiling lamps, facing down -->
    <shape type="rectangle" id="ceiling-lamp-000">
        <transform name="to_world">
            <scale x="0.02823" y="0.02823" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2819" y="2.7980" z="-0.6824"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.374088, 0.347902, 0.306752"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-001">
        <transform name="to_world">
            <scale x="0.03106" y="0.03106" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0182" y="2.7980" z="-2.5446"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="12.3605, 11.4953, 10.1356"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-002">
        <transform name="to_world">
            <scale x="0.0238" y="0.0238" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0714" y="2.7980" z="0.6758"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="106.074, 98.649, 86.9808"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-003">
        <transform name="to_world">
            <scale x="0.04481" y="0.04481" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6395" y="2.7980" z="-1.5091"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.104518, 0.134862, 0.168578"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-004">
        <transform name="to_world">
            <scale x="0.03143" y="0.03143" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1188" y="2.7980" z="-2.3436"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.502144, 0.466994, 0.411758"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-005">
        <transform name="to_world">
            <scale x="0.05987" y="0.05987" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1407" y="2.7980" z="0.8538"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0665955, 0.0619338, 0.0546083"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-006">
        <transform name="to_world">
            <scale x="0.05959" y="0.05959" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.8420" y="2.7980" z="-2.8531"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0796074, 0.0525409, 0.0270665"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-007">
        <transform name="to_world">
            <scale x="0.05823" y="0.05823" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.8734" y="2.7980" z="-3.4221"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0831748, 0.0548954, 0.0282794"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-008">
        <transform name="to_world">
            <scale x="0.02484" y="0.02484" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.7035" y="2.7980" z="-1.2177"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.347166, 0.322864, 0.284676"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-009">
        <transform name="to_world">
            <scale x="0.03786" y="0.03786" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.8745" y="2.7980" z="-0.6730"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.149407, 0.138948, 0.122513"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-010">
        <transform name="to_world">
            <scale x="0.0222" y="0.0222" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1447" y="2.7980" z="0.0582"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.697012, 0.648222, 0.57155"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-011">
        <transform name="to_world">
            <scale x="0.03528" y="0.03528" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3012" y="2.7980" z="1.4348"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.77746, 1.65304, 1.45751"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-012">
        <transform name="to_world">
            <scale x="0.04378" y="0.04378" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5676" y="2.7980" z="-2.9221"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.56964, 1.45976, 1.2871"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-013">
        <transform name="to_world">
            <scale x="0.02046" y="0.02046" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.8715" y="2.7980" z="-0.3655"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.388673, 0.501514, 0.626892"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-014">
        <transform name="to_world">
            <scale x="0.04176" y="0.04176" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.6001" y="2.7980" z="-3.6623"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.275065, 0.354922, 0.443653"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-015">
        <transform name="to_world">
            <scale x="0.0568" y="0.0568" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2196" y="2.7980" z="-3.1493"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0995715, 0.0926015, 0.0816486"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-016">
        <transform name="to_world">
            <scale x="0.0388" y="0.0388" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8433" y="2.7980" z="-1.4869"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.280765, 0.261111, 0.230227"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-017">
        <transform name="to_world">
            <scale x="0.04044" y="0.04044" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5104" y="2.7980" z="0.9371"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.131586, 0.122375, 0.107901"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-018">
        <transform name="to_world">
            <scale x="0.04211" y="0.04211" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.6207" y="2.7980" z="-0.1628"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.587101, 0.546004, 0.481423"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-019">
        <transform name="to_world">
            <scale x="0.03019" y="0.03019" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6467" y="2.7980" z="-3.1973"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.49154, 1.92456, 2.4057"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-020">
        <transform name="to_world">
            <scale x="0.02803" y="0.02803" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2481" y="2.7980" z="-0.4502"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.711207, 0.661422, 0.58319"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-021">
        <transform name="to_world">
            <scale x="0.04307" y="0.04307" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.0058" y="2.7980" z="0.9034"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.133638, 0.124284, 0.109583"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-022">
        <transform name="to_world">
            <scale x="0.03206" y="0.03206" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3509" y="2.7980" z="-1.4556"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="66.5382, 61.8806, 54.5614"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-023">
        <transform name="to_world">
            <scale x="0.057" y="0.057" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8552" y="2.7980" z="-3.7301"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0822436, 0.0764866, 0.0674398"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-024">
        <transform name="to_world">
            <scale x="0.04436" y="0.04436" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3591" y="2.7980" z="-2.6647"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.05107, 1.35622, 1.69528"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-025">
        <transform name="to_world">
            <scale x="0.03333" y="0.03333" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.8350" y="2.7980" z="-2.3287"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.260651, 0.17203, 0.0886214"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-026">
        <transform name="to_world">
            <scale x="0.027" y="0.027" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8792" y="2.7980" z="-0.9251"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.331784, 0.308559, 0.272063"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-027">
        <transform name="to_world">
            <scale x="0.02953" y="0.02953" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1729" y="2.7980" z="-1.2499"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.493429, 0.458889, 0.404611"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-028">
        <transform name="to_world">
            <scale x="0.04709" y="0.04709" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.9257" y="2.7980" z="-0.8925"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.110829, 0.103071, 0.0908801"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-029">
        <transform name="to_world">
            <scale x="0.05447" y="0.05447" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5542" y="2.7980" z="0.0852"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0985753, 0.0650597, 0.0335156"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-030">
        <transform name="to_world">
            <scale x="0.0249" y="0.0249" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5934" y="2.7980" z="-2.3114"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.788446, 1.01735, 1.27169"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-031">
        <transform name="to_world">
            <scale x="0.03269" y="0.03269" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.7552" y="2.7980" z="-1.3055"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.256068, 0.238143, 0.209976"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-032">
        <transform name="to_world">
            <scale x="0.0229" y="0.0229" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.8557" y="2.7980" z="-1.1761"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.40752, 0.378993, 0.334166"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-033">
        <transform name="to_world">
            <scale x="0.02723" y="0.02723" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3137" y="2.7980" z="0.8548"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.263482, 0.339977, 0.424972"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-034">
        <transform name="to_world">
            <scale x="0.04256" y="0.04256" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.5259" y="2.7980" z="-2.8155"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.483517, 0.449671, 0.396484"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-035">
        <transform name="to_world">
            <scale x="0.04863" y="0.04863" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.1500" y="2.7980" z="-0.3924"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.109077, 0.101442, 0.0894434"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-036">
        <transform name="to_world">
            <scale x="0.03719" y="0.03719" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.9895" y="2.7980" z="0.7221"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="4.11405, 3.82607, 3.37352"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-037">
        <transform name="to_world">
            <scale x="0.05246" y="0.05246" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.1928" y="2.7980" z="-3.5943"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.592628, 0.391134, 0.201493"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-038">
        <transform name="to_world">
            <scale x="0.0262" y="0.0262" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5916" y="2.7980" z="-3.5870"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="16.7796, 15.605, 13.7593"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-039">
        <transform name="to_world">
            <scale x="0.04535" y="0.04535" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8907" y="2.7980" z="-2.3416"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.137122, 0.0905003, 0.0466214"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-040">
        <transform name="to_world">
            <scale x="0.02938" y="0.02938" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.4518" y="2.7980" z="-1.7861"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.220957, 0.285106, 0.356382"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-041">
        <transform name="to_world">
            <scale x="0.05241" y="0.05241" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.2205" y="2.7980" z="1.5313"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.319005, 0.296675, 0.261584"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-042">
        <transform name="to_world">
            <scale x="0.05834" y="0.05834" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8693" y="2.7980" z="-2.5229"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0786241, 0.0731204, 0.0644718"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-043">
        <transform name="to_world">
            <scale x="0.05335" y="0.05335" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3291" y="2.7980" z="-2.8149"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.765462, 0.71188, 0.627679"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-044">
        <transform name="to_world">
            <scale x="0.05437" y="0.05437" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.0878" y="2.7980" z="-2.8539"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.07379, 1.38554, 1.73192"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-045">
        <transform name="to_world">
            <scale x="0.03271" y="0.03271" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.9132" y="2.7980" z="-0.9121"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.199682, 0.185704, 0.163739"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-046">
        <transform name="to_world">
            <scale x="0.02323" y="0.02323" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8688" y="2.7980" z="-3.1267"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.578605, 0.38188, 0.196726"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-047">
        <transform name="to_world">
            <scale x="0.03326" y="0.03326" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8587" y="2.7980" z="0.9393"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.640238, 0.595421, 0.524995"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-048">
        <transform name="to_world">
            <scale x="0.0532" y="0.0532" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3906" y="2.7980" z="-0.3510"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="30.6283, 28.4844, 25.1152"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-049">
        <transform name="to_world">
            <scale x="0.05081" y="0.05081" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.1903" y="2.7980" z="-0.1355"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.257338, 0.239324, 0.211017"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-050">
        <transform name="to_world">
            <scale x="0.03081" y="0.03081" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0224" y="2.7980" z="-3.0649"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.710913, 0.469202, 0.24171"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-051">
        <transform name="to_world">
            <scale x="0.03419" y="0.03419" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2224" y="2.7980" z="-2.3536"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.26904, 0.177566, 0.0914735"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-052">
        <transform name="to_world">
            <scale x="0.0475" y="0.0475" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2197" y="2.7980" z="-2.8027"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="24.932, 32.1703, 40.2129"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-053">
        <transform name="to_world">
            <scale x="0.02643" y="0.02643" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3881" y="2.7980" z="-3.4495"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="19.1219, 17.7833, 15.6799"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-054">
        <transform name="to_world">
            <scale x="0.02206" y="0.02206" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.6027" y="2.7980" z="-0.0990"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.560546, 0.723285, 0.904106"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-055">
        <transform name="to_world">
            <scale x="0.02178" y="0.02178" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8214" y="2.7980" z="-2.0506"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.740186, 0.955078, 1.19385"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-056">
        <transform name="to_world">
            <scale x="0.05275" y="0.05275" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.7898" y="2.7980" z="1.4273"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="73.2122, 68.0874, 60.034"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-057">
        <transform name="to_world">
            <scale x="0.03361" y="0.03361" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.2591" y="2.7980" z="0.8762"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.23098, 1.14481, 1.0094"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-058">
        <transform name="to_world">
            <scale x="0.03784" y="0.03784" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.1898" y="2.7980" z="0.9059"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.205753, 0.135797, 0.069956"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-059">
        <transform name="to_world">
            <scale x="0.05985" y="0.05985" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2234" y="2.7980" z="-2.3012"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0595923, 0.0554208, 0.0488657"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-060">
        <transform name="to_world">
            <scale x="0.04546" y="0.04546" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2420" y="2.7980" z="-1.4851"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.318679, 0.296372, 0.261317"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-061">
        <transform name="to_world">
            <scale x="0.05097" y="0.05097" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5418" y="2.7980" z="-2.8149"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="60.942, 56.6761, 49.9724"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-062">
        <transform name="to_world">
            <scale x="0.02943" y="0.02943" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.9080" y="2.7980" z="-0.4014"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="23.9572, 22.2802, 19.6449"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-063">
        <transform name="to_world">
            <scale x="0.02217" y="0.02217" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0727" y="2.7980" z="0.3593"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.434649, 0.404224, 0.356413"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-064">
        <transform name="to_world">
            <scale x="0.02619" y="0.02619" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1748" y="2.7980" z="-3.3433"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="52.19, 48.5367, 42.7958"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-065">
        <transform name="to_world">
            <scale x="0.05238" y="0.05238" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.2208" y="2.7980" z="1.5383"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.69594, 0.647224, 0.570671"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-066">
        <transform name="to_world">
            <scale x="0.03636" y="0.03636" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3848" y="2.7980" z="0.6194"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.549642, 0.511167, 0.450707"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-067">
        <transform name="to_world">
            <scale x="0.03497" y="0.03497" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.2831" y="2.7980" z="-1.4906"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.17462, 0.162396, 0.143188"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-068">
        <transform name="to_world">
            <scale x="0.03342" y="0.03342" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0791" y="2.7980" z="-1.0439"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="142.636, 94.1395, 48.4961"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-069">
        <transform name="to_world">
            <scale x="0.0419" y="0.0419" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3379" y="2.7980" z="-1.2423"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.121559, 0.11305, 0.0996788"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-070">
        <transform name="to_world">
            <scale x="0.0556" y="0.0556" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6204" y="2.7980" z="-2.3569"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.105047, 0.0693313, 0.0357161"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-071">
        <transform name="to_world">
            <scale x="0.03764" y="0.03764" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8424" y="2.7980" z="-0.9841"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="43.6808, 40.6231, 35.8183"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-072">
        <transform name="to_world">
            <scale x="0.03482" y="0.03482" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.9248" y="2.7980" z="1.4843"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.206681, 0.192213, 0.169479"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-073">
        <transform name="to_world">
            <scale x="0.03701" y="0.03701" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1964" y="2.7980" z="-2.5840"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.547852, 0.509502, 0.449239"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-074">
        <transform name="to_world">
            <scale x="0.02406" y="0.02406" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2369" y="2.7980" z="-2.0872"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.11734, 1.96912, 1.73622"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-075">
        <transform name="to_world">
            <scale x="0.05949" y="0.05949" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8894" y="2.7980" z="-2.8664"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0857114, 0.0565695, 0.0291419"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-076">
        <transform name="to_world">
            <scale x="0.04848" y="0.04848" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6796" y="2.7980" z="-0.9537"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="4.47652, 4.16316, 3.67074"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-077">
        <transform name="to_world">
            <scale x="0.03806" y="0.03806" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.1603" y="2.7980" z="1.2676"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.147387, 0.13707, 0.120857"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-078">
        <transform name="to_world">
            <scale x="0.04132" y="0.04132" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.5913" y="2.7980" z="1.0026"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.202923, 0.188718, 0.166397"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-079">
        <transform name="to_world">
            <scale x="0.0443" y="0.0443" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.9088" y="2.7980" z="0.4267"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.855712, 0.795812, 0.701684"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-080">
        <transform name="to_world">
            <scale x="0.03424" y="0.03424" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.7650" y="2.7980" z="-3.3861"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.445509, 0.414323, 0.365317"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-081">
        <transform name="to_world">
            <scale x="0.03887" y="0.03887" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.9042" y="2.7980" z="0.1260"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.08968, 2.87341, 2.53354"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-082">
        <transform name="to_world">
            <scale x="0.02118" y="0.02118" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1194" y="2.7980" z="-0.7406"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.678619, 0.447888, 0.23073"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-083">
        <transform name="to_world">
            <scale x="0.03399" y="0.03399" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.2190" y="2.7980" z="0.4131"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.160467, 0.207054, 0.258817"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-084">
        <transform name="to_world">
            <scale x="0.04589" y="0.04589" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1305" y="2.7980" z="0.9050"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.187693, 0.123877, 0.0638157"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-085">
        <transform name="to_world">
            <scale x="0.05123" y="0.05123" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3961" y="2.7980" z="-1.2041"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0981082, 0.126591, 0.158239"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-086">
        <transform name="to_world">
            <scale x="0.03628" y="0.03628" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1615" y="2.7980" z="-1.8435"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.603367, 0.398222, 0.205145"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-087">
        <transform name="to_world">
            <scale x="0.05783" y="0.05783" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.2749" y="2.7980" z="-2.3122"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0564266, 0.0728085, 0.0910106"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-088">
        <transform name="to_world">
            <scale x="0.02223" y="0.02223" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8744" y="2.7980" z="-0.4714"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.449308, 0.417857, 0.368433"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-089">
        <transform name="to_world">
            <scale x="0.03884" y="0.03884" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3633" y="2.7980" z="-2.5285"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="6.36737, 8.21597, 10.27"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-090">
        <transform name="to_world">
            <scale x="0.04808" y="0.04808" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.9650" y="2.7980" z="-3.7250"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.25315, 0.326645, 0.408306"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-091">
        <transform name="to_world">
            <scale x="0.03653" y="0.03653" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5195" y="2.7980" z="1.1870"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.171981, 0.221911, 0.277389"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-092">
        <transform name="to_world">
            <scale x="0.02829" y="0.02829" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1630" y="2.7980" z="-1.5028"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="199.089, 256.889, 321.111"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-093">
        <transform name="to_world">
            <scale x="0.03185" y="0.03185" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.0642" y="2.7980" z="0.6047"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.81616, 1.68903, 1.48925"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-094">
        <transform name="to_world">
            <scale x="0.03366" y="0.03366" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6269" y="2.7980" z="-0.6791"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.339015, 0.315284, 0.277992"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-095">
        <transform name="to_world">
            <scale x="0.0294" y="0.0294" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3754" y="2.7980" z="0.0722"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.654165, 0.608374, 0.536416"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-096">
        <transform name="to_world">
            <scale x="0.03739" y="0.03739" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.4865" y="2.7980" z="-2.0506"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="22.6941, 21.1055, 18.6091"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-097">
        <transform name="to_world">
            <scale x="0.04232" y="0.04232" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.3101" y="2.7980" z="-3.7306"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.318112, 0.295844, 0.260852"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-098">
        <transform name="to_world">
            <scale x="0.04394" y="0.04394" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.4529" y="2.7980" z="-3.1263"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.354899, 0.234233, 0.120666"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-099">
        <transform name="to_world">
            <scale x="0.04831" y="0.04831" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.2418" y="2.7980" z="0.3825"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.121891, 0.0804483, 0.041443"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-100">
        <transform name="to_world">
            <scale x="0.03328" y="0.03328" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.9494" y="2.7980" z="-1.5028"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.192701, 0.179212, 0.158014"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-101">
        <transform name="to_world">
            <scale x="0.02315" y="0.02315" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2038" y="2.7980" z="-0.0932"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.401813, 0.373686, 0.329487"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-102">
        <transform name="to_world">
            <scale x="0.02743" y="0.02743" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.2518" y="2.7980" z="0.6231"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.294911, 0.274267, 0.241827"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-103">
        <transform name="to_world">
            <scale x="0.04782" y="0.04782" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8190" y="2.7980" z="-2.3522"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0960903, 0.089364, 0.0787941"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-104">
        <transform name="to_world">
            <scale x="0.03154" y="0.03154" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5261" y="2.7980" z="-1.8228"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="7.22823, 6.72225, 5.92715"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-105">
        <transform name="to_world">
            <scale x="0.0539" y="0.0539" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.4731" y="2.7980" z="0.4219"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.213403, 0.140846, 0.072557"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-106">
        <transform name="to_world">
            <scale x="0.03576" y="0.03576" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.6240" y="2.7980" z="0.1532"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.172442, 0.160371, 0.141403"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-107">
        <transform name="to_world">
            <scale x="0.02455" y="0.02455" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2464" y="2.7980" z="-1.7021"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.39739, 3.15957, 2.78586"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-108">
        <transform name="to_world">
            <scale x="0.04282" y="0.04282" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8859" y="2.7980" z="-1.5590"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.274599, 0.354322, 0.442902"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-109">
        <transform name="to_world">
            <scale x="0.05697" y="0.05697" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.9283" y="2.7980" z="-1.4951"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0733458, 0.0682116, 0.0601436"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-110">
        <transform name="to_world">
            <scale x="0.02741" y="0.02741" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.8843" y="2.7980" z="-3.7016"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.25599, 1.62064, 2.0258"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-111">
        <transform name="to_world">
            <scale x="0.03922" y="0.03922" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1781" y="2.7980" z="-1.0255"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.220277, 0.204857, 0.180627"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-112">
        <transform name="to_world">
            <scale x="0.05272" y="0.05272" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1690" y="2.7980" z="-3.0905"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="5.20844, 6.72057, 8.40071"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-113">
        <transform name="to_world">
            <scale x="0.02053" y="0.02053" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8035" y="2.7980" z="0.0563"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="6.70129, 4.42285, 2.27844"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-114">
        <transform name="to_world">
            <scale x="0.02459" y="0.02459" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6816" y="2.7980" z="-0.3815"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.511249, 0.337424, 0.173825"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-115">
        <transform name="to_world">
            <scale x="0.05168" y="0.05168" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3366" y="2.7980" z="-2.8061"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="15.0144, 9.90951, 5.1049"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-116">
        <transform name="to_world">
            <scale x="0.02312" y="0.02312" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.9017" y="2.7980" z="0.0535"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.45754, 0.961977, 0.495564"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-117">
        <transform name="to_world">
            <scale x="0.0463" y="0.0463" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6305" y="2.7980" z="0.8897"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.03217, 0.95992, 0.846381"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-118">
        <transform name="to_world">
            <scale x="0.05502" y="0.05502" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.9676" y="2.7980" z="0.1895"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0710773, 0.0661019, 0.0582834"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-119">
        <transform name="to_world">
            <scale x="0.03092" y="0.03092" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.1664" y="2.7980" z="-2.5937"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.167053, 0.215553, 0.269441"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-120">
        <transform name="to_world">
            <scale x="0.05775" y="0.05775" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.2128" y="2.7980" z="-3.7045"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0888576, 0.058646, 0.0302116"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-121">
        <transform name="to_world">
            <scale x="0.05775" y="0.05775" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.2353" y="2.7980" z="-3.6588"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0803833, 0.0747565, 0.0659143"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-122">
        <transform name="to_world">
            <scale x="0.02093" y="0.02093" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.7837" y="2.7980" z="-1.7967"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.90207, 1.76893, 1.5597"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-123">
        <transform name="to_world">
            <scale x="0.03774" y="0.03774" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8609" y="2.7980" z="-1.2609"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.453951, 0.422174, 0.37224"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-124">
        <transform name="to_world">
            <scale x="0.04521" y="0.04521" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.9116" y="2.7980" z="1.2699"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.14908, 0.138645, 0.122246"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-125">
        <transform name="to_world">
            <scale x="0.02043" y="0.02043" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6170" y="2.7980" z="-2.9106"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.676853, 0.446723, 0.23013"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-126">
        <transform name="to_world">
            <scale x="0.05738" y="0.05738" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.9692" y="2.7980" z="-3.3261"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.32655, 2.19552, 1.13103"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-127">
        <transform name="to_world">
            <scale x="0.05901" y="0.05901" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6621" y="2.7980" z="-1.4983"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.118643, 0.110338, 0.0972871"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-128">
        <transform name="to_world">
            <scale x="0.0433" y="0.0433" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.4835" y="2.7980" z="1.4617"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.114878, 0.106837, 0.0942003"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-129">
        <transform name="to_world">
            <scale x="0.02164" y="0.02164" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.2303" y="2.7980" z="-2.0741"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.456065, 0.42414, 0.373973"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-130">
        <transform name="to_world">
            <scale x="0.0395" y="0.0395" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.9117" y="2.7980" z="-0.1064"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.580653, 0.540007, 0.476135"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-131">
        <transform name="to_world">
            <scale x="0.02498" y="0.02498" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1633" y="2.7980" z="-3.7206"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.13354, 1.0542, 0.929506"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-132">
        <transform name="to_world">
            <scale x="0.03683" y="0.03683" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1892" y="2.7980" z="-2.8290"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.236019, 0.155772, 0.0802464"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-133">
        <transform name="to_world">
            <scale x="0.0446" y="0.0446" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.2437" y="2.7980" z="-1.7286"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.123498, 0.114853, 0.101269"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-134">
        <transform name="to_world">
            <scale x="0.04604" y="0.04604" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.9973" y="2.7980" z="0.5838"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.101528, 0.0944209, 0.0832528"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-135">
        <transform name="to_world">
            <scale x="0.0341" y="0.0341" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.2894" y="2.7980" z="-0.3889"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="4.72354, 4.3929, 3.87331"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-136">
        <transform name="to_world">
            <scale x="0.02533" y="0.02533" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6112" y="2.7980" z="0.9221"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="6.22985, 5.79376, 5.10848"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-137">
        <transform name="to_world">
            <scale x="0.03514" y="0.03514" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3733" y="2.7980" z="-3.0530"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.264329, 0.245826, 0.21675"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-138">
        <transform name="to_world">
            <scale x="0.05008" y="0.05008" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8418" y="2.7980" z="-1.7691"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.64614, 1.53091, 1.34984"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-139">
        <transform name="to_world">
            <scale x="0.02229" y="0.02229" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.5954" y="2.7980" z="-0.4307"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.88281, 2.42943, 3.03678"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-140">
        <transform name="to_world">
            <scale x="0.02246" y="0.02246" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.1563" y="2.7980" z="0.6629"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.954094, 0.887307, 0.782357"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-141">
        <transform name="to_world">
            <scale x="0.04235" y="0.04235" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.9931" y="2.7980" z="1.2700"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.375013, 0.348762, 0.30751"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-142">
        <transform name="to_world">
            <scale x="0.0597" y="0.0597" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.3156" y="2.7980" z="-0.6672"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.121228, 0.112742, 0.099407"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-143">
        <transform name="to_world">
            <scale x="0.04986" y="0.04986" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.7551" y="2.7980" z="-0.7449"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.118494, 0.0782063, 0.0402881"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-144">
        <transform name="to_world">
            <scale x="0.05434" y="0.05434" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5822" y="2.7980" z="-1.7341"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0723524, 0.0672877, 0.059329"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-145">
        <transform name="to_world">
            <scale x="0.0576" y="0.0576" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.5947" y="2.7980" z="0.6890"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0649142, 0.0603702, 0.0532296"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-146">
        <transform name="to_world">
            <scale x="0.04281" y="0.04281" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1303" y="2.7980" z="-0.1088"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.152541, 0.196827, 0.246033"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-147">
        <transform name="to_world">
            <scale x="0.02528" y="0.02528" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8480" y="2.7980" z="-2.7929"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.335008, 0.311557, 0.274706"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-148">
        <transform name="to_world">
            <scale x="0.02014" y="0.02014" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0746" y="2.7980" z="-1.5437"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="12.8848, 11.9828, 10.5655"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-149">
        <transform name="to_world">
            <scale x="0.03401" y="0.03401" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8989" y="2.7980" z="-2.5426"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="66.4784, 61.825, 54.5123"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-150">
        <transform name="to_world">
            <scale x="0.0479" y="0.0479" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5738" y="2.7980" z="-0.9504"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.0983, 2.88142, 2.54061"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-151">
        <transform name="to_world">
            <scale x="0.03337" y="0.03337" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6404" y="2.7980" z="-3.0670"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.204526, 0.190209, 0.167711"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-152">
        <transform name="to_world">
            <scale x="0.04776" y="0.04776" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2032" y="2.7980" z="-3.4505"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="28.3373, 18.7026, 9.63467"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-153">
        <transform name="to_world">
            <scale x="0.02995" y="0.02995" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6808" y="2.7980" z="-2.5984"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="96.313, 124.275, 155.344"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-154">
        <transform name="to_world">
            <scale x="0.02206" y="0.02206" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.9138" y="2.7980" z="-3.0538"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.42579, 1.60102, 0.82477"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-155">
        <transform name="to_world">
            <scale x="0.04445" y="0.04445" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1769" y="2.7980" z="-1.6962"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.121408, 0.112909, 0.0995543"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-156">
        <transform name="to_world">
            <scale x="0.02616" y="0.02616" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2468" y="2.7980" z="1.1944"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.497174, 0.328135, 0.169039"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-157">
        <transform name="to_world">
            <scale x="0.0538" y="0.0538" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5166" y="2.7980" z="-0.7640"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.188038, 0.174875, 0.154191"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-158">
        <transform name="to_world">
            <scale x="0.03391" y="0.03391" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3980" y="2.7980" z="-2.0088"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.09527, 3.9939, 4.99238"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-159">
        <transform name="to_world">
            <scale x="0.03016" y="0.03016" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0332" y="2.7980" z="-2.2868"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.35597, 1.26105, 1.11189"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-160">
        <transform name="to_world">
            <scale x="0.0284" y="0.0284" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5581" y="2.7980" z="0.3082"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.798976, 1.03094, 1.28867"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-161">
        <transform name="to_world">
            <scale x="0.0343" y="0.0343" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.8589" y="2.7980" z="-0.1603"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="23.9852, 22.3062, 19.6678"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-162">
        <transform name="to_world">
            <scale x="0.05113" y="0.05113" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6831" y="2.7980" z="-1.2251"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.94225, 1.94188, 1.00036"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-163">
        <transform name="to_world">
            <scale x="0.05557" y="0.05557" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0322" y="2.7980" z="-3.6085"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0972167, 0.0904116, 0.0797177"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-164">
        <transform name="to_world">
            <scale x="0.03206" y="0.03206" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5860" y="2.7980" z="1.2526"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="23.7602, 22.097, 19.4834"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-165">
        <transform name="to_world">
            <scale x="0.02545" y="0.02545" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5981" y="2.7980" z="-2.5902"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.436864, 0.28833, 0.148534"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-166">
        <transform name="to_world">
            <scale x="0.04795" y="0.04795" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.2269" y="2.7980" z="-2.3795"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.66942, 3.41257, 3.00893"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-167">
        <transform name="to_world">
            <scale x="0.02318" y="0.02318" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5739" y="2.7980" z="0.3471"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.19021, 2.03689, 1.79597"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-168">
        <transform name="to_world">
            <scale x="0.04297" y="0.04297" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5337" y="2.7980" z="1.4264"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.256133, 0.169048, 0.0870854"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-169">
        <transform name="to_world">
            <scale x="0.04414" y="0.04414" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2731" y="2.7980" z="0.8544"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.734551, 0.484804, 0.249747"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-170">
        <transform name="to_world">
            <scale x="0.03424" y="0.03424" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2740" y="2.7980" z="-2.7760"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="14.9128, 9.84243, 5.07034"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-171">
        <transform name="to_world">
            <scale x="0.03534" y="0.03534" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0818" y="2.7980" z="0.9080"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.84678, 2.38294, 2.97867"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-172">
        <transform name="to_world">
            <scale x="0.05575" y="0.05575" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.9103" y="2.7980" z="-0.1011"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.557772, 0.518728, 0.457373"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-173">
        <transform name="to_world">
            <scale x="0.05646" y="0.05646" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6268" y="2.7980" z="1.4040"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.00909, 1.86846, 1.64746"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-174">
        <transform name="to_world">
            <scale x="0.04172" y="0.04172" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5245" y="2.7980" z="-3.4716"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.126263, 0.117425, 0.103536"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-175">
        <transform name="to_world">
            <scale x="0.04079" y="0.04079" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.0083" y="2.7980" z="-1.7918"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.223336, 0.207703, 0.183136"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-176">
        <transform name="to_world">
            <scale x="0.03945" y="0.03945" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8190" y="2.7980" z="0.8848"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.314006, 0.405169, 0.506461"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-177">
        <transform name="to_world">
            <scale x="0.04552" y="0.04552" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.4984" y="2.7980" z="-2.3376"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.140093, 0.130286, 0.114876"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-178">
        <transform name="to_world">
            <scale x="0.0279" y="0.0279" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.4467" y="2.7980" z="1.3911"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.369972, 0.244182, 0.125791"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-179">
        <transform name="to_world">
            <scale x="0.02552" y="0.02552" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.5350" y="2.7980" z="-2.6073"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.812105, 0.755257, 0.665926"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-180">
        <transform name="to_world">
            <scale x="0.02013" y="0.02013" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3422" y="2.7980" z="1.1377"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="38.3932, 35.7057, 31.4824"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-181">
        <transform name="to_world">
            <scale x="0.03067" y="0.03067" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6584" y="2.7980" z="-0.2035"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.407502, 0.378977, 0.334152"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-182">
        <transform name="to_world">
            <scale x="0.02478" y="0.02478" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8998" y="2.7980" z="-2.9212"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.58799, 1.47683, 1.30216"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-183">
        <transform name="to_world">
            <scale x="0.02058" y="0.02058" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3600" y="2.7980" z="-0.7478"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.669394, 0.622536, 0.548903"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-184">
        <transform name="to_world">
            <scale x="0.0327" y="0.0327" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1877" y="2.7980" z="-3.3985"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="6.13863, 5.70892, 5.03367"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-185">
        <transform name="to_world">
            <scale x="0.02364" y="0.02364" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.8692" y="2.7980" z="-3.1867"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.38287, 0.356069, 0.313954"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-186">
        <transform name="to_world">
            <scale x="0.02226" y="0.02226" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1204" y="2.7980" z="0.5993"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.322555, 0.4162, 0.520249"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-187">
        <transform name="to_world">
            <scale x="0.02288" y="0.02288" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2335" y="2.7980" z="-1.4858"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="4.58442, 4.26351, 3.75923"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-188">
        <transform name="to_world">
            <scale x="0.04204" y="0.04204" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.9885" y="2.7980" z="-1.7377"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="6.01104, 7.75618, 9.69522"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-189">
        <transform name="to_world">
            <scale x="0.04585" y="0.04585" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5801" y="2.7980" z="-3.3836"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.09375, 0.120968, 0.15121"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-190">
        <transform name="to_world">
            <scale x="0.05753" y="0.05753" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3945" y="2.7980" z="-0.9019"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="14.6767, 13.6494, 12.0349"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-191">
        <transform name="to_world">
            <scale x="0.0256" y="0.0256" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8784" y="2.7980" z="-3.3953"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.96417, 2.75668, 2.43062"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-192">
        <transform name="to_world">
            <scale x="0.0338" y="0.0338" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1895" y="2.7980" z="-2.0743"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.615904, 0.572791, 0.505041"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-193">
        <transform name="to_world">
            <scale x="0.04698" y="0.04698" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.6001" y="2.7980" z="-1.4777"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.538288, 0.500608, 0.441396"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-194">
        <transform name="to_world">
            <scale x="0.03373" y="0.03373" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8895" y="2.7980" z="0.6663"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="42.2624, 39.304, 34.6551"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-195">
        <transform name="to_world">
            <scale x="0.04778" y="0.04778" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.9053" y="2.7980" z="1.2301"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.112313, 0.104451, 0.0920968"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-196">
        <transform name="to_world">
            <scale x="0.03227" y="0.03227" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.3000" y="2.7980" z="-0.9051"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.0986, 2.8817, 2.54085"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-197">
        <transform name="to_world">
            <scale x="0.02152" y="0.02152" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.4788" y="2.7980" z="-2.2592"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.78018, 2.49492, 1.28526"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-198">
        <transform name="to_world">
            <scale x="0.04057" y="0.04057" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.2562" y="2.7980" z="-0.6745"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.184045, 0.12147, 0.0625753"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-199">
        <transform name="to_world">
            <scale x="0.02628" y="0.02628" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6572" y="2.7980" z="-0.2308"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="10.9604, 10.1932, 8.98756"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-200">
        <transform name="to_world">
            <scale x="0.02815" y="0.02815" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.3012" y="2.7980" z="-2.6534"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.402938, 0.374732, 0.330409"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-201">
        <transform name="to_world">
            <scale x="0.0589" y="0.0589" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.5030" y="2.7980" z="-0.6825"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.346799, 0.228887, 0.117912"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-202">
        <transform name="to_world">
            <scale x="0.05477" y="0.05477" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3895" y="2.7980" z="0.1820"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0554454, 0.0715425, 0.0894281"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-203">
        <transform name="to_world">
            <scale x="0.04448" y="0.04448" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.1353" y="2.7980" z="-3.1296"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.128166, 0.119194, 0.105096"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-204">
        <transform name="to_world">
            <scale x="0.03331" y="0.03331" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0537" y="2.7980" z="0.1252"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="136.866, 127.285, 112.23"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-205">
        <transform name="to_world">
            <scale x="0.05002" y="0.05002" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2487" y="2.7980" z="0.3815"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.107587, 0.100056, 0.0882211"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-206">
        <transform name="to_world">
            <scale x="0.04933" y="0.04933" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.9403" y="2.7980" z="-0.6938"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.296426, 0.195641, 0.100785"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-207">
        <transform name="to_world">
            <scale x="0.02507" y="0.02507" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8090" y="2.7980" z="-0.7623"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.294691, 0.380247, 0.475309"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-208">
        <transform name="to_world">
            <scale x="0.02816" y="0.02816" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.2710" y="2.7980" z="-3.6030"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="61.3287, 57.0357, 50.2895"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-209">
        <transform name="to_world">
            <scale x="0.04214" y="0.04214" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.4686" y="2.7980" z="1.2374"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.193861, 0.180291, 0.158966"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-210">
        <transform name="to_world">
            <scale x="0.05777" y="0.05777" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.0579" y="2.7980" z="-0.9755"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="16.3993, 15.2513, 13.4474"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-211">
        <transform name="to_world">
            <scale x="0.0407" y="0.0407" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8973" y="2.7980" z="-1.9790"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.50139, 3.25629, 2.87114"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-212">
        <transform name="to_world">
            <scale x="0.05084" y="0.05084" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2950" y="2.7980" z="-1.0353"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0894467, 0.0831854, 0.0733463"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-213">
        <transform name="to_world">
            <scale x="0.05295" y="0.05295" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5584" y="2.7980" z="-1.8378"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0884323, 0.0822421, 0.0725145"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-214">
        <transform name="to_world">
            <scale x="0.02496" y="0.02496" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.2098" y="2.7980" z="1.2594"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.425736, 0.395934, 0.349103"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-215">
        <transform name="to_world">
            <scale x="0.03027" y="0.03027" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.5477" y="2.7980" z="-0.9497"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="29.3709, 19.3848, 9.98612"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-216">
        <transform name="to_world">
            <scale x="0.05727" y="0.05727" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8030" y="2.7980" z="-3.0741"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.453767, 0.422003, 0.372089"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-217">
        <transform name="to_world">
            <scale x="0.03927" y="0.03927" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2209" y="2.7980" z="0.3479"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.330284, 0.307164, 0.270833"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-218">
        <transform name="to_world">
            <scale x="0.02632" y="0.02632" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.9080" y="2.7980" z="1.4882"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.31232, 0.290458, 0.256103"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-219">
        <transform name="to_world">
            <scale x="0.05056" y="0.05056" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5968" y="2.7980" z="-2.5110"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.733797, 0.484306, 0.249491"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-220">
        <transform name="to_world">
            <scale x="0.0262" y="0.0262" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1433" y="2.7980" z="-0.7477"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.70521, 0.465438, 0.239771"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-221">
        <transform name="to_world">
            <scale x="0.04317" y="0.04317" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3851" y="2.7980" z="-0.1177"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.115356, 0.107281, 0.0945919"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-222">
        <transform name="to_world">
            <scale x="0.04985" y="0.04985" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5412" y="2.7980" z="-0.4917"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.27253, 0.17987, 0.0926602"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-223">
        <transform name="to_world">
            <scale x="0.05597" y="0.05597" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6756" y="2.7980" z="-3.7350"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0737818, 0.068617, 0.060501"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-224">
        <transform name="to_world">
            <scale x="0.0247" y="0.0247" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.2570" y="2.7980" z="0.4574"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.728803, 0.940391, 1.17549"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-225">
        <transform name="to_world">
            <scale x="0.04043" y="0.04043" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1034" y="2.7980" z="-2.0342"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.145537, 0.13535, 0.119341"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-226">
        <transform name="to_world">
            <scale x="0.03207" y="0.03207" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.3028" y="2.7980" z="1.4072"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.283645, 0.26379, 0.232589"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-227">
        <transform name="to_world">
            <scale x="0.04172" y="0.04172" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0168" y="2.7980" z="-0.2314"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.186855, 0.123324, 0.0635305"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-228">
        <transform name="to_world">
            <scale x="0.05315" y="0.05315" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5975" y="2.7980" z="-0.6828"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.63949, 3.38472, 2.98438"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-229">
        <transform name="to_world">
            <scale x="0.05766" y="0.05766" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2481" y="2.7980" z="0.7028"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.42874, 1.60297, 0.825772"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-230">
        <transform name="to_world">
            <scale x="0.02175" y="0.02175" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5783" y="2.7980" z="-1.9689"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="5.1019, 3.36725, 1.73465"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-231">
        <transform name="to_world">
            <scale x="0.05761" y="0.05761" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8854" y="2.7980" z="-1.2405"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0760203, 0.0706989, 0.0623367"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-232">
        <transform name="to_world">
            <scale x="0.05364" y="0.05364" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.2385" y="2.7980" z="-3.1258"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0779785, 0.07252, 0.0639424"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-233">
        <transform name="to_world">
            <scale x="0.05212" y="0.05212" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8683" y="2.7980" z="0.6379"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0790728, 0.0735377, 0.0648397"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-234">
        <transform name="to_world">
            <scale x="0.04674" y="0.04674" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.0918" y="2.7980" z="-1.1646"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.959087, 0.891951, 0.786451"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-235">
        <transform name="to_world">
            <scale x="0.05184" y="0.05184" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.4491" y="2.7980" z="-1.5456"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="33.7965, 22.3057, 11.4908"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-236">
        <transform name="to_world">
            <scale x="0.03649" y="0.03649" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0029" y="2.7980" z="-2.7765"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.192397, 0.178929, 0.157765"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-237">
        <transform name="to_world">
            <scale x="0.02752" y="0.02752" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.4759" y="2.7980" z="-1.3077"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.618168, 0.574896, 0.506898"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-238">
        <transform name="to_world">
            <scale x="0.02761" y="0.02761" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.3010" y="2.7980" z="-3.3171"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.78729, 1.66218, 1.46557"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-239">
        <transform name="to_world">
            <scale x="0.04405" y="0.04405" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.5972" y="2.7980" z="0.0493"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="30.497, 28.3622, 25.0075"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-240">
        <transform name="to_world">
            <scale x="0.03195" y="0.03195" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3671" y="2.7980" z="-0.8901"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.21216, 0.197309, 0.173971"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-241">
        <transform name="to_world">
            <scale x="0.04825" y="0.04825" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3523" y="2.7980" z="-3.4628"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.35628, 1.26134, 1.11215"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-242">
        <transform name="to_world">
            <scale x="0.03455" y="0.03455" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.2230" y="2.7980" z="-2.6092"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.237572, 0.156798, 0.0807745"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-243">
        <transform name="to_world">
            <scale x="0.05461" y="0.05461" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8885" y="2.7980" z="0.9544"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0718151, 0.0667881, 0.0588884"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-244">
        <transform name="to_world">
            <scale x="0.0576" y="0.0576" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8283" y="2.7980" z="-0.3772"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.220467, 0.205034, 0.180783"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-245">
        <transform name="to_world">
            <scale x="0.05253" y="0.05253" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.0049" y="2.7980" z="0.3128"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.125426, 0.161839, 0.202299"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-246">
        <transform name="to_world">
            <scale x="0.02255" y="0.02255" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1583" y="2.7980" z="-1.4962"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.714038, 0.664056, 0.585511"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-247">
        <transform name="to_world">
            <scale x="0.03474" y="0.03474" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0278" y="2.7980" z="-1.3112"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.139432, 0.179912, 0.22489"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-248">
        <transform name="to_world">
            <scale x="0.04609" y="0.04609" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6036" y="2.7980" z="-2.0309"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.696555, 0.89878, 1.12348"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-249">
        <transform name="to_world">
            <scale x="0.02961" y="0.02961" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2681" y="2.7980" z="0.1562"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.245827, 0.228619, 0.201578"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-250">
        <transform name="to_world">
            <scale x="0.03965" y="0.03965" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.7720" y="2.7980" z="0.3440"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.216672, 0.201505, 0.177671"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-251">
        <transform name="to_world">
            <scale x="0.0589" y="0.0589" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6323" y="2.7980" z="0.6106"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0917514, 0.0605559, 0.0311955"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-252">
        <transform name="to_world">
            <scale x="0.03139" y="0.03139" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.0686" y="2.7980" z="0.4577"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="101.579, 94.4683, 83.2946"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-253">
        <transform name="to_world">
            <scale x="0.04325" y="0.04325" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.0100" y="2.7980" z="1.4701"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.163376, 0.15194, 0.133969"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-254">
        <transform name="to_world">
            <scale x="0.04429" y="0.04429" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.5308" y="2.7980" z="-3.7408"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.58893, 0.547705, 0.482923"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-255">
        <transform name="to_world">
            <scale x="0.04909" y="0.04909" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3100" y="2.7980" z="-3.0708"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="4.47875, 4.16524, 3.67258"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-256">
        <transform name="to_world">
            <scale x="0.02574" y="0.02574" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8920" y="2.7980" z="-2.5942"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="174.962, 162.715, 143.469"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-257">
        <transform name="to_world">
            <scale x="0.04019" y="0.04019" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.4621" y="2.7980" z="-1.3088"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.195476, 0.181793, 0.16029"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-258">
        <transform name="to_world">
            <scale x="0.05351" y="0.05351" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0732" y="2.7980" z="-2.0044"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.102875, 0.0956741, 0.0843578"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-259">
        <transform name="to_world">
            <scale x="0.02579" y="0.02579" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5525" y="2.7980" z="0.3791"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="17.0364, 11.244, 5.79239"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-260">
        <transform name="to_world">
            <scale x="0.03439" y="0.03439" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2152" y="2.7980" z="0.1524"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="16.4442, 15.2931, 13.4842"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-261">
        <transform name="to_world">
            <scale x="0.02208" y="0.02208" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.1487" y="2.7980" z="-1.7581"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.636811, 0.592235, 0.522185"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-262">
        <transform name="to_world">
            <scale x="0.02303" y="0.02303" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.4804" y="2.7980" z="0.5864"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="48.7085, 45.2989, 39.941"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-263">
        <transform name="to_world">
            <scale x="0.04606" y="0.04606" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0039" y="2.7980" z="-1.7418"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.100624, 0.0935805, 0.0825119"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-264">
        <transform name="to_world">
            <scale x="0.04355" y="0.04355" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1382" y="2.7980" z="0.1260"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.138161, 0.128489, 0.113292"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-265">
        <transform name="to_world">
            <scale x="0.02943" y="0.02943" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5221" y="2.7980" z="-3.3151"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.59176, 1.48033, 1.30524"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-266">
        <transform name="to_world">
            <scale x="0.02828" y="0.02828" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3772" y="2.7980" z="-0.1844"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="20.5342, 19.0968, 16.838"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-267">
        <transform name="to_world">
            <scale x="0.02716" y="0.02716" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.2065" y="2.7980" z="-0.1364"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="22.0602, 20.516, 18.0894"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-268">
        <transform name="to_world">
            <scale x="0.03351" y="0.03351" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.6882" y="2.7980" z="1.1851"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.11055, 1.03281, 0.910653"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-269">
        <transform name="to_world">
            <scale x="0.02454" y="0.02454" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.3958" y="2.7980" z="1.2675"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.298919, 0.385702, 0.482127"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-270">
        <transform name="to_world">
            <scale x="0.02058" y="0.02058" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1695" y="2.7980" z="-0.3464"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="34.0894, 31.7031, 27.9533"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-271">
        <transform name="to_world">
            <scale x="0.04291" y="0.04291" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.3309" y="2.7980" z="-2.3512"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.137481, 0.127857, 0.112734"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-272">
        <transform name="to_world">
            <scale x="0.0582" y="0.0582" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0184" y="2.7980" z="-0.6479"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.236601, 0.305291, 0.381614"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-273">
        <transform name="to_world">
            <scale x="0.02501" y="0.02501" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0089" y="2.7980" z="-0.4727"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="22.9687, 21.3609, 18.8343"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-274">
        <transform name="to_world">
            <scale x="0.03494" y="0.03494" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.5996" y="2.7980" z="-2.0160"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="6.28005, 5.84045, 5.14964"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-275">
        <transform name="to_world">
            <scale x="0.05239" y="0.05239" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.4448" y="2.7980" z="-3.4670"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="4.99476, 4.64513, 4.09571"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-276">
        <transform name="to_world">
            <scale x="0.04201" y="0.04201" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.1622" y="2.7980" z="-1.9760"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.28312, 1.1933, 1.05216"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-277">
        <transform name="to_world">
            <scale x="0.02038" y="0.02038" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.4883" y="2.7980" z="-0.9607"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="6.49223, 6.03777, 5.32362"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-278">
        <transform name="to_world">
            <scale x="0.04068" y="0.04068" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.9757" y="2.7980" z="-2.3475"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.10043, 1.9534, 1.72235"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-279">
        <transform name="to_world">
            <scale x="0.03679" y="0.03679" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.1438" y="2.7980" z="-1.2783"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="9.92011, 12.8001, 16.0002"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-280">
        <transform name="to_world">
            <scale x="0.04726" y="0.04726" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.9350" y="2.7980" z="-2.6016"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.126281, 0.0833453, 0.0429354"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-281">
        <transform name="to_world">
            <scale x="0.05376" y="0.05376" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8964" y="2.7980" z="-0.1080"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.601183, 0.77572, 0.969651"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-282">
        <transform name="to_world">
            <scale x="0.05881" y="0.05881" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1059" y="2.7980" z="1.5315"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="21.2242, 14.008, 7.21623"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-283">
        <transform name="to_world">
            <scale x="0.05589" y="0.05589" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.2773" y="2.7980" z="-1.8110"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.959096, 0.633003, 0.326093"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-284">
        <transform name="to_world">
            <scale x="0.0278" y="0.0278" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6982" y="2.7980" z="-0.3470"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.711574, 0.661764, 0.58349"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-285">
        <transform name="to_world">
            <scale x="0.04161" y="0.04161" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.9131" y="2.7980" z="-3.6403"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.20513, 1.12077, 0.988208"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-286">
        <transform name="to_world">
            <scale x="0.03416" y="0.03416" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.2515" y="2.7980" z="1.4912"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.149421, 0.192801, 0.241001"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-287">
        <transform name="to_world">
            <scale x="0.05827" y="0.05827" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8492" y="2.7980" z="-2.1253"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0476191, 0.061444, 0.076805"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-288">
        <transform name="to_world">
            <scale x="0.02236" y="0.02236" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="2.1899" y="2.7980" z="1.2690"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.731949, 0.483086, 0.248863"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-289">
        <transform name="to_world">
            <scale x="0.05665" y="0.05665" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.8761" y="2.7980" z="0.4650"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.83387, 2.6355, 2.32377"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-290">
        <transform name="to_world">
            <scale x="0.0543" y="0.0543" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0862" y="2.7980" z="1.5312"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0957631, 0.0632036, 0.0325594"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-291">
        <transform name="to_world">
            <scale x="0.03382" y="0.03382" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.0288" y="2.7980" z="1.1180"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="62.2987, 57.9378, 51.0849"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-292">
        <transform name="to_world">
            <scale x="0.04469" y="0.04469" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.9896" y="2.7980" z="-2.0701"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.106399, 0.137289, 0.171611"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-293">
        <transform name="to_world">
            <scale x="0.02084" y="0.02084" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.5427" y="2.7980" z="-3.0906"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.810224, 0.753508, 0.664384"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-294">
        <transform name="to_world">
            <scale x="0.04943" y="0.04943" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.6663" y="2.7980" z="0.6629"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.48874, 0.454529, 0.400767"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-295">
        <transform name="to_world">
            <scale x="0.04782" y="0.04782" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.7710" y="2.7980" z="1.1306"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.136619, 0.127056, 0.112028"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-296">
        <transform name="to_world">
            <scale x="0.0568" y="0.0568" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-2.1446" y="2.7980" z="-0.3949"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0892992, 0.0589375, 0.0303617"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-297">
        <transform name="to_world">
            <scale x="0.05891" y="0.05891" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.5582" y="2.7980" z="0.0926"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0812612, 0.0536324, 0.0276288"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-298">
        <transform name="to_world">
            <scale x="0.03205" y="0.03205" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.0303" y="2.7980" z="-3.3716"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.28671, 0.26664, 0.235102"/></emitter>
    </shape>
    <shape type="rectangle" id="ceiling-lamp-299">
        <transform name="to_world">
            <scale x="0.04488" y="0.04488" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2783" y="2.7980" z="-1.1575"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.188337, 0.175153, 0.154436"/></emitter>
    </shape>

    <!-- 80 wall lamps, facing into the room -->
    <shape type="rectangle" id="wall-lamp-000">
        <transform name="to_world">
            <scale x="0.03455" y="0.03455" z="1"/>
            <translate x="2.0958" y="1.9876" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.404901, 0.376558, 0.332019"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-001">
        <transform name="to_world">
            <scale x="0.0325" y="0.0325" z="1"/>
            <translate x="1.5357" y="1.9754" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="124.771, 160.995, 201.243"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-002">
        <transform name="to_world">
            <scale x="0.02545" y="0.02545" z="1"/>
            <translate x="-2.1053" y="1.5048" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.375025, 0.348773, 0.307521"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-003">
        <transform name="to_world">
            <scale x="0.03085" y="0.03085" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.4357" z="0.0462"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="7.11634, 6.6182, 5.8354"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-004">
        <transform name="to_world">
            <scale x="0.03994" y="0.03994" z="1"/>
            <translate x="-2.2228" y="0.9828" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.86053, 0.56795, 0.29258"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-005">
        <transform name="to_world">
            <scale x="0.03665" y="0.03665" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.6100" z="-0.7505"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="39.1259, 36.3871, 32.0832"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-006">
        <transform name="to_world">
            <scale x="0.04506" y="0.04506" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.1754" z="-2.7050"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="52.6665, 48.9798, 43.1865"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-007">
        <transform name="to_world">
            <scale x="0.03439" y="0.03439" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.9780" z="0.4033"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.24283, 0.160268, 0.0825622"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-008">
        <transform name="to_world">
            <scale x="0.04877" y="0.04877" z="1"/>
            <translate x="0.5051" y="1.3302" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="8.2188, 7.64348, 6.73942"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-009">
        <transform name="to_world">
            <scale x="0.04014" y="0.04014" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.4717" z="-2.1833"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.589058, 0.547823, 0.483027"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-010">
        <transform name="to_world">
            <scale x="0.03426" y="0.03426" z="1"/>
            <translate x="2.0059" y="1.2834" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.192436, 0.178965, 0.157797"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-011">
        <transform name="to_world">
            <scale x="0.03273" y="0.03273" z="1"/>
            <translate x="1.1307" y="1.7941" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="104.851, 135.291, 169.114"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-012">
        <transform name="to_world">
            <scale x="0.02085" y="0.02085" z="1"/>
            <translate x="-1.7952" y="2.1931" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.490923, 0.456558, 0.402557"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-013">
        <transform name="to_world">
            <scale x="0.03781" y="0.03781" z="1"/>
            <translate x="0.2387" y="1.4031" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.282715, 0.364794, 0.455992"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-014">
        <transform name="to_world">
            <scale x="0.04231" y="0.04231" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.9121" z="-1.7570"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="12.3554, 11.4905, 10.1314"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-015">
        <transform name="to_world">
            <scale x="0.03337" y="0.03337" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.7415" z="-2.6488"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.226021, 0.210199, 0.185337"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-016">
        <transform name="to_world">
            <scale x="0.0499" y="0.0499" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="2.3206" z="-2.8953"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="9.49776, 8.83292, 7.78816"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-017">
        <transform name="to_world">
            <scale x="0.03261" y="0.03261" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.7861" z="-3.1513"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.242025, 0.225083, 0.19846"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-018">
        <transform name="to_world">
            <scale x="0.0397" y="0.0397" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.6903" z="0.0518"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.135638, 0.126143, 0.111223"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-019">
        <transform name="to_world">
            <scale x="0.04373" y="0.04373" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.6408" z="-2.4201"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.14057, 0.13073, 0.115267"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-020">
        <transform name="to_world">
            <scale x="0.02811" y="0.02811" z="1"/>
            <translate x="-0.6231" y="2.1048" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.270253, 0.251335, 0.221607"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-021">
        <transform name="to_world">
            <scale x="0.03538" y="0.03538" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="2.0007" z="-2.4459"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.170616, 0.158673, 0.139905"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-022">
        <transform name="to_world">
            <scale x="0.04996" y="0.04996" z="1"/>
            <translate x="-0.5541" y="2.0865" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.62776, 1.51382, 1.33477"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-023">
        <transform name="to_world">
            <scale x="0.03746" y="0.03746" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="2.3587" z="-1.2634"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.309902, 0.288209, 0.25412"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-024">
        <transform name="to_world">
            <scale x="0.02511" y="0.02511" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="2.1975" z="1.1822"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.61703, 2.43384, 2.14597"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-025">
        <transform name="to_world">
            <scale x="0.03835" y="0.03835" z="1"/>
            <translate x="0.6957" y="1.2348" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.167204, 0.155499, 0.137107"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-026">
        <transform name="to_world">
            <scale x="0.0282" y="0.0282" z="1"/>
            <translate x="-0.7898" y="2.1872" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="268.367, 249.581, 220.061"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-027">
        <transform name="to_world">
            <scale x="0.04703" y="0.04703" z="1"/>
            <translate x="0.4241" y="1.7941" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.115127, 0.107068, 0.0944043"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-028">
        <transform name="to_world">
            <scale x="0.02005" y="0.02005" z="1"/>
            <translate x="0.7982" y="2.0115" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.39348, 2.22594, 1.96265"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-029">
        <transform name="to_world">
            <scale x="0.04572" y="0.04572" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="2.2518" z="-3.6703"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.875594, 0.814302, 0.717987"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-030">
        <transform name="to_world">
            <scale x="0.036" y="0.036" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="2.1240" z="-2.8268"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.164743, 0.153211, 0.135089"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-031">
        <transform name="to_world">
            <scale x="0.02298" y="0.02298" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.5328" z="-1.2976"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="187.532, 123.771, 63.7609"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-032">
        <transform name="to_world">
            <scale x="0.04867" y="0.04867" z="1"/>
            <translate x="0.4481" y="1.7696" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="6.53969, 6.08192, 5.36255"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-033">
        <transform name="to_world">
            <scale x="0.02092" y="0.02092" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="2.0926" z="0.2670"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.10064, 2.8836, 2.54253"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-034">
        <transform name="to_world">
            <scale x="0.02528" y="0.02528" z="1"/>
            <translate x="-0.4871" y="2.4362" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.346883, 0.322601, 0.284444"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-035">
        <transform name="to_world">
            <scale x="0.0395" y="0.0395" z="1"/>
            <translate x="1.4043" y="1.8005" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.171446, 0.159445, 0.140586"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-036">
        <transform name="to_world">
            <scale x="0.0282" y="0.0282" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.1436" z="-0.3023"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.708553, 0.658954, 0.581013"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-037">
        <transform name="to_world">
            <scale x="0.02976" y="0.02976" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.0971" z="0.7215"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="12.2444, 15.7992, 19.749"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-038">
        <transform name="to_world">
            <scale x="0.04724" y="0.04724" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.8239" z="0.0989"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.228536, 0.212538, 0.187399"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-039">
        <transform name="to_world">
            <scale x="0.02594" y="0.02594" z="1"/>
            <translate x="1.0009" y="1.5129" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.03801, 0.965345, 0.851165"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-040">
        <transform name="to_world">
            <scale x="0.04335" y="0.04335" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="2.0278" z="-0.7735"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.258272, 0.240193, 0.211783"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-041">
        <transform name="to_world">
            <scale x="0.03029" y="0.03029" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.4266" z="-2.4974"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="108.158, 100.587, 88.6897"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-042">
        <transform name="to_world">
            <scale x="0.03309" y="0.03309" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.7694" z="0.7623"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="5.55624, 5.16731, 4.55612"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-043">
        <transform name="to_world">
            <scale x="0.03244" y="0.03244" z="1"/>
            <translate x="-2.2912" y="2.3388" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.289152, 0.268911, 0.237104"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-044">
        <transform name="to_world">
            <scale x="0.04666" y="0.04666" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.1630" z="-1.9098"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.131416, 0.0867345, 0.0446814"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-045">
        <transform name="to_world">
            <scale x="0.02188" y="0.02188" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.1936" z="-1.1265"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.620326, 0.409415, 0.210911"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-046">
        <transform name="to_world">
            <scale x="0.03661" y="0.03661" z="1"/>
            <translate x="1.9493" y="0.9223" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.212318, 0.14013, 0.0721881"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-047">
        <transform name="to_world">
            <scale x="0.04536" y="0.04536" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.3652" z="-2.9060"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.10889, 0.101267, 0.0892896"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-048">
        <transform name="to_world">
            <scale x="0.04679" y="0.04679" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.4055" z="1.3269"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.57186, 3.31853, 4.14817"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-049">
        <transform name="to_world">
            <scale x="0.02415" y="0.02415" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.1971" z="0.0189"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.386135, 0.359106, 0.316631"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-050">
        <transform name="to_world">
            <scale x="0.03993" y="0.03993" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.0063" z="-0.4771"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="24.3604, 22.6552, 19.9756"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-051">
        <transform name="to_world">
            <scale x="0.04342" y="0.04342" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.1403" z="-1.2404"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.293826, 0.273259, 0.240938"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-052">
        <transform name="to_world">
            <scale x="0.03265" y="0.03265" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="2.0509" z="-0.7042"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.232763, 0.216469, 0.190866"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-053">
        <transform name="to_world">
            <scale x="0.03391" y="0.03391" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="2.1410" z="-1.8107"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.259592, 0.241421, 0.212866"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-054">
        <transform name="to_world">
            <scale x="0.03591" y="0.03591" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="2.1710" z="-2.6428"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.319599, 0.297227, 0.262071"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-055">
        <transform name="to_world">
            <scale x="0.04685" y="0.04685" z="1"/>
            <translate x="2.2513" y="2.3577" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0994458, 0.0924846, 0.0815456"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-056">
        <transform name="to_world">
            <scale x="0.03537" y="0.03537" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.5559" z="-3.0165"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.84937, 1.71991, 1.51648"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-057">
        <transform name="to_world">
            <scale x="0.03117" y="0.03117" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.3749" z="-1.8178"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.256824, 0.238846, 0.210595"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-058">
        <transform name="to_world">
            <scale x="0.03281" y="0.03281" z="1"/>
            <translate x="1.6624" y="1.4277" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.56981, 1.03607, 0.533735"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-059">
        <transform name="to_world">
            <scale x="0.03649" y="0.03649" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="2.1849" z="0.9627"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="2.51344, 1.65887, 0.85457"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-060">
        <transform name="to_world">
            <scale x="0.03687" y="0.03687" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="2.2678" z="-3.2061"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.3552, 0.234432, 0.120768"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-061">
        <transform name="to_world">
            <scale x="0.02086" y="0.02086" z="1"/>
            <translate x="0.9168" y="1.2978" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.528392, 0.491404, 0.433281"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-062">
        <transform name="to_world">
            <scale x="0.02372" y="0.02372" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.7615" z="-0.2714"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="20.9503, 19.4837, 17.1792"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-063">
        <transform name="to_world">
            <scale x="0.04675" y="0.04675" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.0288" z="-3.2309"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0976749, 0.0908377, 0.0800934"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-064">
        <transform name="to_world">
            <scale x="0.04391" y="0.04391" z="1"/>
            <translate x="-0.7151" y="2.2882" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.197236, 0.130176, 0.0670603"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-065">
        <transform name="to_world">
            <scale x="0.04271" y="0.04271" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.4465" z="-3.4084"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.144129, 0.13404, 0.118185"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-066">
        <transform name="to_world">
            <scale x="0.02982" y="0.02982" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.9407" z="0.4988"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.373048, 0.246212, 0.126836"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-067">
        <transform name="to_world">
            <scale x="0.04428" y="0.04428" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.1503" z="-0.6856"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="15.3195, 10.1109, 5.20864"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-068">
        <transform name="to_world">
            <scale x="0.03394" y="0.03394" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="2.1262" z="-2.4096"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.635063, 0.590608, 0.520752"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-069">
        <transform name="to_world">
            <scale x="0.03151" y="0.03151" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.4326" z="1.2182"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.77904, 1.6545, 1.45881"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-070">
        <transform name="to_world">
            <scale x="0.0489" y="0.0489" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.5143" z="0.2697"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.360588, 0.335347, 0.295682"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-071">
        <transform name="to_world">
            <scale x="0.0325" y="0.0325" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.3601" z="-1.4197"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.256781, 0.238807, 0.210561"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-072">
        <transform name="to_world">
            <scale x="0.03558" y="0.03558" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="0.9891" z="-0.0791"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.542074, 0.699451, 0.874314"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-073">
        <transform name="to_world">
            <scale x="0.02754" y="0.02754" z="1"/>
            <translate x="0.9610" y="1.2182" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.285613, 0.26562, 0.234202"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-074">
        <transform name="to_world">
            <scale x="0.03627" y="0.03627" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.9634" z="-2.3185"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="1.64877, 1.53336, 1.35199"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-075">
        <transform name="to_world">
            <scale x="0.04176" y="0.04176" z="1"/>
            <rotate y="1" angle="-90"/>
            <translate x="2.4980" y="1.6861" z="-3.2483"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.123305, 0.114674, 0.10111"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-076">
        <transform name="to_world">
            <scale x="0.04929" y="0.04929" z="1"/>
            <translate x="1.6574" y="1.6965" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.385999, 0.358979, 0.316519"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-077">
        <transform name="to_world">
            <scale x="0.02577" y="0.02577" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="0.9816" z="-3.1268"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.341887, 0.317954, 0.280347"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-078">
        <transform name="to_world">
            <scale x="0.04125" y="0.04125" z="1"/>
            <translate x="-2.2458" y="1.6061" z="-3.9980"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.165606, 0.154014, 0.135797"/></emitter>
    </shape>
    <shape type="rectangle" id="wall-lamp-079">
        <transform name="to_world">
            <scale x="0.04989" y="0.04989" z="1"/>
            <rotate y="1" angle="90"/>
            <translate x="-2.4980" y="1.1740" z="-3.2697"/>
        </transform>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="52.0058, 48.3654, 42.6448"/></emitter>
    </shape>

    <!-- 19 small glowing spheres hanging at various heights -->
    <shape type="sphere" id="hanging-lamp-00">
        <point name="center" value="1.2986, 1.6986, 0.0016"/>
        <float name="radius" value="0.02313"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.281281, 0.185645, 0.0956355"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-01">
        <point name="center" value="-1.2411, 2.2269, -3.6711"/>
        <float name="radius" value="0.01762"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="5.47819, 5.09472, 4.49211"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-02">
        <point name="center" value="-0.8608, 1.7801, 0.0662"/>
        <float name="radius" value="0.01853"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.320447, 0.211495, 0.108952"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-03">
        <point name="center" value="0.6601, 2.1393, -1.2315"/>
        <float name="radius" value="0.02412"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.539156, 0.501415, 0.442108"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-04">
        <point name="center" value="2.1822, 2.3669, -0.9686"/>
        <float name="radius" value="0.02438"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.151266, 0.140678, 0.124038"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-05">
        <point name="center" value="-2.1203, 1.7780, -1.8384"/>
        <float name="radius" value="0.02767"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.182861, 0.120688, 0.0621726"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-06">
        <point name="center" value="-0.5712, 1.5563, -3.4617"/>
        <float name="radius" value="0.02631"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.201582, 0.187471, 0.165297"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-07">
        <point name="center" value="0.6671, 2.2128, -3.1957"/>
        <float name="radius" value="0.02835"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0851666, 0.079205, 0.0698366"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-08">
        <point name="center" value="-2.0714, 2.4279, -2.7962"/>
        <float name="radius" value="0.01778"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.216278, 0.201138, 0.177348"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-09">
        <point name="center" value="-0.6406, 1.5961, -2.4836"/>
        <float name="radius" value="0.02452"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="9.46996, 8.80706, 7.76537"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-10">
        <point name="center" value="0.9431, 1.5835, -0.8286"/>
        <float name="radius" value="0.02675"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.106752, 0.0992794, 0.0875367"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-11">
        <point name="center" value="0.0394, 1.8290, -0.7048"/>
        <float name="radius" value="0.02945"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.773931, 0.510795, 0.263137"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-12">
        <point name="center" value="-1.1435, 2.2093, -1.0473"/>
        <float name="radius" value="0.02133"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.189568, 0.176299, 0.155446"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-13">
        <point name="center" value="1.8802, 2.4599, -2.4056"/>
        <float name="radius" value="0.02801"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.0872366, 0.0811301, 0.071534"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-14">
        <point name="center" value="0.9886, 2.1418, -1.6814"/>
        <float name="radius" value="0.0254"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.125765, 0.116961, 0.103127"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-15">
        <point name="center" value="1.3860, 2.4909, 0.3098"/>
        <float name="radius" value="0.01568"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="20.8466, 13.7587, 7.08783"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-16">
        <point name="center" value="0.0579, 2.5452, -1.8252"/>
        <float name="radius" value="0.02193"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="0.142331, 0.132368, 0.116712"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-17">
        <point name="center" value="2.1901, 2.1302, -0.9809"/>
        <float name="radius" value="0.02788"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="3.00344, 1.98227, 1.02117"/></emitter>
    </shape>
    <shape type="sphere" id="hanging-lamp-18">
        <point name="center" value="-1.0387, 2.3743, -0.0251"/>
        <float name="radius" value="0.02642"/>
        <ref id="lamp"/>
        <emitter type="area"><rgb name="radiance" value="7.92777, 7.37283, 6.50077"/></emitter>
    </shape>

    <!-- one point light, a bare warm bulb above the table, as bright as the brightest lamp -->
    <emitter type="point">
        <point name="position" value="0.0, 2.1, -2.35"/>
        <rgb name="intensity" value="0.282016, 0.18613, 0.0958854"/>
    </emitter>
</scene>
