<?xml version="1.0" encoding="utf-8"?>
<!-- The objects of filter_edges.xml and filters.xml: thin bars, a disk and a ball on a dark
     backdrop, lit from behind the camera. -->
<scene version="3.0.0">
    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.8, 0.75, 0.7"/>
    </bsdf>
    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0.02, 0.02, 0.02"/>
    </bsdf>

    <!-- the backdrop -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <translate z="-1"/>
        </transform>
        <ref id="black"/>
    </shape>
    <!-- thin bars, 0.04 wide (about a pixel), from horizontal to vertical -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.2" y="0.02"/><rotate z="1" angle="3"/>
            <translate x="-0.3" y="1.2"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.2" y="0.02"/><rotate z="1" angle="17"/>
            <translate x="-0.3" y="0.6"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.2" y="0.03"/><rotate z="1" angle="38"/>
            <translate x="-0.2" y="-0.1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.0" y="0.02"/><rotate z="1" angle="63"/>
            <translate x="-1.1" y="-0.6"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.0" y="0.025"/><rotate z="1" angle="88"/>
            <translate x="1.25" y="0.2"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.35"/><translate x="0.55" y="-1.05"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.05" y="0.95" z="0"/>
        <float name="radius" value="0.3"/>
        <ref id="white"/>
    </shape>

    <!-- the light, behind the camera and out of its view -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="2"/>
            <rotate x="1" angle="180"/>
            <translate y="1" z="7"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6, 6, 6"/>
        </emitter>
    </shape>
</scene>
