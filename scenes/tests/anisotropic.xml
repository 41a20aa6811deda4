<?xml version="1.0" encoding="utf-8"?>
<!-- Brushed metals: anisotropic roughness (alpha_u along dp/du, alpha_v across it). A turned
     aluminium ball (GGX, its grain circling its vertical axis: the highlight stretches
     vertically) on a brushed copper plate (Beckmann, grain along x: the reflection of the
     light smears along z), under a square light and a dim sky. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="5"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 4.2" target="0, 0.45, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="64"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="roughconductor" id="turned_aluminium">
        <string name="distribution" value="ggx"/>
        <float name="alpha_u" value="0.04"/>
        <float name="alpha_v" value="0.35"/>
        <string name="material" value="Al"/>
    </bsdf>
    <bsdf type="roughconductor" id="brushed_copper">
        <string name="distribution" value="beckmann"/>
        <float name="alpha_u" value="0.4"/>
        <float name="alpha_v" value="0.06"/>
        <string name="material" value="Cu"/>
    </bsdf>

    <shape type="sphere">
        <float name="radius" value="0.6"/>
        <!-- the object's z axis (the poles of u, v) turned to world y -->
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate y="0.6"/>
        </transform>
        <ref id="turned_aluminium"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="2"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="brushed_copper"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.4"/>
            <rotate x="1" angle="20"/>
            <translate x="-0.6" y="1.5" z="-2.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="22, 21, 19"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.08, 0.09, 0.11"/>
    </emitter>
</scene>
