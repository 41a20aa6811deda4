<?xml version="1.0" encoding="utf-8"?>
<!-- The Veach plates (scenes/veach_mis.xml) under Mitsuba's direct integrator, at 96 x 64, with
     $emitter_samples light and $bsdf_samples BSDF samples, and two things only one strategy
     reaches: a point light above the plates (light sampling only: black at emitter_samples 0)
     and a mirror ball among the lights (BSDF sampling only: black at bsdf_samples 0). The
     references are Mitsuba 3's at (1, 3), (0, 1) and (1, 0), and at (3, 1) with the point
     light off ($point = 0): Mitsuba's direct integrator counts every sample of a delta light
     in full, so that its point light is emitter_samples times too bright. -->
<scene version="3.0.0">
    <default name="emitter_samples" value="1"/>
    <default name="bsdf_samples" value="1"/>
    <default name="point" value="6, 5, 4"/>
    <integrator type="direct">
        <integer name="emitter_samples" value="$emitter_samples"/>
        <integer name="bsdf_samples" value="$bsdf_samples"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="42"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 2.6, 12" target="0, 1.1, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="96"/>
            <integer name="height" value="64"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="backdrop"><rgb name="reflectance" value="0.3, 0.3, 0.3"/></bsdf>
    <shape type="rectangle" id="plate0">
        <transform name="to_world">
            <scale x="0.55" y="4.6" z="1"/>
            <lookat origin="0, -1.05, 3.9" target="0, -0.0537646, 3.98669" up="1, 0, 0"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="none"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
            <rgb name="specular_reflectance" value="0.75, 0.75, 0.75"/>
        </bsdf>
    </shape>
    <shape type="rectangle" id="plate1">
        <transform name="to_world">
            <scale x="0.55" y="4.6" z="1"/>
            <lookat origin="0, -0.45, 2.6" target="0, 0.537206, 2.75945" up="1, 0, 0"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="none"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.12"/>
            <rgb name="specular_reflectance" value="0.75, 0.75, 0.75"/>
        </bsdf>
    </shape>
    <shape type="rectangle" id="plate2">
        <transform name="to_world">
            <scale x="0.55" y="4.6" z="1"/>
            <lookat origin="0, 0.15, 1.3" target="0, 1.12286, 1.53141" up="1, 0, 0"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="none"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.04"/>
            <rgb name="specular_reflectance" value="0.75, 0.75, 0.75"/>
        </bsdf>
    </shape>
    <shape type="rectangle" id="plate3">
        <transform name="to_world">
            <scale x="0.55" y="4.6" z="1"/>
            <lookat origin="0, 0.75, 0" target="0, 1.69887, 0.315675" up="1, 0, 0"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="none"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.01"/>
            <rgb name="specular_reflectance" value="0.75, 0.75, 0.75"/>
        </bsdf>
    </shape>
    <shape type="sphere" id="light0">
        <point name="center" value="-3.75, 3.3, -2.5"/>
        <float name="radius" value="0.03"/>
        <emitter type="area">
            <rgb name="radiance" value="500, 390, 275"/>
        </emitter>
    </shape>
    <shape type="sphere" id="light1">
        <point name="center" value="-1.25, 3.3, -2.5"/>
        <float name="radius" value="0.1"/>
        <emitter type="area">
            <rgb name="radiance" value="27, 45, 27"/>
        </emitter>
    </shape>
    <shape type="sphere" id="light2">
        <point name="center" value="1.25, 3.3, -2.5"/>
        <float name="radius" value="0.3"/>
        <emitter type="area">
            <rgb name="radiance" value="2.75, 3.5, 5"/>
        </emitter>
    </shape>
    <shape type="sphere" id="light3">
        <point name="center" value="3.75, 3.3, -2.5"/>
        <float name="radius" value="0.9"/>
        <emitter type="area">
            <rgb name="radiance" value="0.555556, 0.305556, 0.472222"/>
        </emitter>
    </shape>
    <shape type="sphere" id="mirror-ball">
        <point name="center" value="-2.5, 2.2, -2.0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="conductor">
            <string name="material" value="none"/>
            <rgb name="specular_reflectance" value="0.8, 0.8, 0.8"/>
        </bsdf>
    </shape>
    <emitter type="point">
        <point name="position" value="3.5, 2.0, 3.0"/>
        <rgb name="intensity" value="$point"/>
    </emitter>
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="30"/>
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-1.6" z="0"/>
        </transform>
        <ref id="backdrop"/>
    </shape>
    <shape type="rectangle" id="back-wall">
        <transform name="to_world">
            <scale value="30"/>
            <translate x="0" y="0" z="-6"/>
        </transform>
        <ref id="backdrop"/>
    </shape>
    <shape type="rectangle" id="fill-light">
        <transform name="to_world">
            <scale x="4" y="2" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="9" z="8"/>
        </transform>
        <ref id="backdrop"/>
        <emitter type="area"><rgb name="radiance" value="0.9, 0.9, 0.9"/></emitter>
    </shape>
</scene>
