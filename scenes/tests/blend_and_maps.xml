<?xml version="1.0" encoding="utf-8"?>
<!-- BSDFs made of others: a ball blending a dark blue rough plastic and a polished gold
     (GGX, alpha 0.05) by a bitmap weight (blendbsdf; a blend with a smooth mirror is
     blend_mirror.xml's); a ball of rough plastic with a
     normal map of domes (normalmap) and its diffuse colour from the grid image; a ball of
     the same plastic bump-mapped by the domes' heights (bumpmap); a floor blending a
     diffuse and a rough metal at a constant weight. Under a square light and a sky. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 2.0, 5.0" target="0, 0.55, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="80"/>
            <integer name="height" value="64"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="roughplastic" id="tiles">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.2"/>
        <texture type="bitmap" name="diffuse_reflectance">
            <string name="filename" value="textures/grid.png"/>
        </texture>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="3"/>
        </transform>
        <bsdf type="blendbsdf">
            <float name="weight" value="0.4"/>
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.45, 0.42, 0.38"/>
            </bsdf>
            <bsdf type="roughconductor">
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.12"/>
                <string name="material" value="Cu"/>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.6"/>
        <transform name="to_world">
            <rotate x="1" angle="-70"/>
            <translate x="-1.45" y="0.6" z="-0.3"/>
        </transform>
        <bsdf type="blendbsdf">
            <texture type="bitmap" name="weight">
                <string name="filename" value="textures/blotches.png"/>
                <transform name="to_uv">
                    <scale x="2" y="1"/>
                </transform>
            </texture>
            <bsdf type="roughplastic">
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.3"/>
                <rgb name="diffuse_reflectance" value="0.05, 0.1, 0.35"/>
            </bsdf>
            <bsdf type="roughconductor">
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.05"/>
                <string name="material" value="Au"/>
            </bsdf>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.6"/>
        <transform name="to_world">
            <rotate x="1" angle="-60"/>
            <rotate y="1" angle="30"/>
            <translate x="0" y="0.6" z="-0.8"/>
        </transform>
        <bsdf type="normalmap">
            <texture type="bitmap" name="normalmap">
                <boolean name="raw" value="true"/>
                <string name="filename" value="textures/domes.png"/>
                <transform name="to_uv">
                    <scale x="4" y="2"/>
                </transform>
            </texture>
            <ref id="tiles"/>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.55"/>
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="1.45" y="0.55" z="-0.2"/>
        </transform>
        <bsdf type="bumpmap">
            <float name="scale" value="0.03"/>
            <texture type="bitmap" name="height">
                <boolean name="raw" value="true"/>
                <string name="filename" value="textures/domes_height.png"/>
                <transform name="to_uv">
                    <scale x="4" y="2"/>
                </transform>
            </texture>
            <ref id="tiles"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <scale value="0.8"/>
            <translate x="0.6" y="4.2" z="0.8"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="11, 10.5, 10"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.35, 0.38, 0.45"/>
    </emitter>
</scene>
