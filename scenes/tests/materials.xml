<?xml version="1.0" encoding="utf-8"?>
<!-- Nine balls, one per material of the Mitsuba 3 plugins that published scenes use beyond
     diffuse / conductor / dielectric: smooth and rough plastic (GGX, Beckmann), rough glass
     (GGX, Beckmann), a thin pane, rough gold (Beckmann, named material), polished copper
     (GGX alpha 0, named material) and brushed aluminium. Under a square light and a dim sky. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="10"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 4.2, 5.6" target="0, 0.1, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="128"/>
            <integer name="height" value="128"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="floor">
        <rgb name="reflectance" value="0.45, 0.45, 0.4"/>
    </bsdf>
    <bsdf type="plastic" id="plastic">
        <rgb name="diffuse_reflectance" value="0.7, 0.12, 0.1"/>
        <float name="int_ior" value="1.5"/>
    </bsdf>
    <bsdf type="roughplastic" id="roughplastic_ggx">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.2"/>
        <rgb name="diffuse_reflectance" value="0.1, 0.25, 0.7"/>
    </bsdf>
    <bsdf type="roughplastic" id="roughplastic_beckmann">
        <float name="alpha" value="0.3"/>
        <rgb name="diffuse_reflectance" value="0.15, 0.6, 0.15"/>
    </bsdf>
    <bsdf type="roughdielectric" id="roughglass_ggx">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.15"/>
        <float name="int_ior" value="1.5"/>
    </bsdf>
    <bsdf type="roughdielectric" id="roughglass_beckmann">
        <float name="alpha" value="0.3"/>
        <string name="int_ior" value="diamond"/>
    </bsdf>
    <bsdf type="thindielectric" id="pane">
        <float name="int_ior" value="1.5"/>
    </bsdf>
    <bsdf type="roughconductor" id="gold">
        <string name="distribution" value="beckmann"/>
        <float name="alpha" value="0.2"/>
        <string name="material" value="Au"/>
    </bsdf>
    <bsdf type="roughconductor" id="copper">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0"/>
        <string name="material" value="Cu"/>
    </bsdf>
    <bsdf type="conductor" id="chrome">
        <string name="material" value="Cr"/>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="8"/>
            <rotate x="1" angle="-90"/>
            <translate y="-0.5"/>
        </transform>
        <ref id="floor"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="1.2"/>
            <rotate x="1" angle="90"/>
            <translate x="-1" y="4" z="1"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6, 6, 6"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.25, 0.3, 0.4"/>
    </emitter>

    <shape type="sphere"><point name="center" value="-1.3, 0, -1.3"/><float name="radius" value="0.5"/><ref id="plastic"/></shape>
    <shape type="sphere"><point name="center" value="0, 0, -1.3"/><float name="radius" value="0.5"/><ref id="roughplastic_ggx"/></shape>
    <shape type="sphere"><point name="center" value="1.3, 0, -1.3"/><float name="radius" value="0.5"/><ref id="roughplastic_beckmann"/></shape>
    <shape type="sphere"><point name="center" value="-1.3, 0, 0"/><float name="radius" value="0.5"/><ref id="roughglass_ggx"/></shape>
    <shape type="sphere"><point name="center" value="0, 0, 0"/><float name="radius" value="0.5"/><ref id="roughglass_beckmann"/></shape>
    <shape type="sphere"><point name="center" value="1.3, 0, 0"/><float name="radius" value="0.5"/><ref id="pane"/></shape>
    <shape type="sphere"><point name="center" value="-1.3, 0, 1.3"/><float name="radius" value="0.5"/><ref id="gold"/></shape>
    <shape type="sphere"><point name="center" value="0, 0, 1.3"/><float name="radius" value="0.5"/><ref id="copper"/></shape>
    <shape type="sphere"><point name="center" value="1.3, 0, 1.3"/><float name="radius" value="0.5"/><ref id="chrome"/></shape>
</scene>
