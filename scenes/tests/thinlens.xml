<?xml version="1.0" encoding="utf-8"?>
<!-- Depth of field: a thin lens focused on the middle of three balls in a row (the near and
     far ones blur), over a checkerboard floor, under a square light and a dim sky. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="thinlens">
        <float name="fov" value="35"/>
        <float name="aperture_radius" value="0.12"/>
        <float name="focus_distance" value="4.6"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 5" target="0, 0.3, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.15, 0.18, 0.25"/></emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.8"/><rotate x="1" angle="90"/><translate y="3"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="12"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="6"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.7"/><rgb name="color1" value="0.15"/>
                <transform name="to_uv"><scale value="12"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.1" y="0.4" z="1.8"/><float name="radius" value="0.4"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.2, 0.15"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.4" z="0"/><float name="radius" value="0.4"/>
        <bsdf type="roughconductor"><string name="material" value="Au"/>
            <string name="distribution" value="ggx"/><float name="alpha" value="0.2"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.1" y="0.4" z="-2.2"/><float name="radius" value="0.4"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.15, 0.3, 0.7"/></bsdf>
    </shape>
</scene>
