<?xml version="1.0" encoding="utf-8"?>
<!-- Roughness given by textures, where Mitsuba 3 allows it: a gold ball (roughconductor,
     GGX) whose alpha is a checkerboard of 0.03 and 0.35; a carbon ball (roughconductor,
     Beckmann) whose alpha_u and alpha_v are swapped checkerboards of 0.05 and 0.3 (an
     anisotropic weave); a glass ball (roughdielectric, GGX) whose alpha is a
     checkerboard of 0.06 and 0.4; a rough aluminium floor (roughconductor, GGX) whose
     alpha is the luminance of the grid image, bilinear. Under a square light and a sky. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 5.2" target="0, 0.55, 0" up="0, 1, 0"/>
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

    <shape type="rectangle">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <scale value="3"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <string name="material" value="Al"/>
            <texture type="bitmap" name="alpha">
                <string name="filename" value="textures/grid.png"/>
                <transform name="to_uv">
                    <scale x="2" y="2"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.6"/>
        <transform name="to_world">
            <rotate x="1" angle="-70"/>
            <translate x="-1.45" y="0.6" z="-0.3"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <string name="material" value="Au"/>
            <texture type="checkerboard" name="alpha">
                <float name="color0" value="0.03"/>
                <float name="color1" value="0.35"/>
                <transform name="to_uv">
                    <scale x="8" y="4"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.6"/>
        <transform name="to_world">
            <rotate x="1" angle="-60"/>
            <rotate y="1" angle="30"/>
            <translate x="0" y="0.6" z="-0.8"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="distribution" value="beckmann"/>
            <string name="material" value="a-C"/>
            <texture type="checkerboard" name="alpha_u">
                <float name="color0" value="0.05"/>
                <float name="color1" value="0.3"/>
                <transform name="to_uv">
                    <scale x="10" y="5"/>
                </transform>
            </texture>
            <texture type="checkerboard" name="alpha_v">
                <float name="color0" value="0.3"/>
                <float name="color1" value="0.05"/>
                <transform name="to_uv">
                    <scale x="10" y="5"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="sphere">
        <float name="radius" value="0.55"/>
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="1.45" y="0.55" z="-0.2"/>
        </transform>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="int_ior" value="1.5"/>
            <texture type="checkerboard" name="alpha">
                <float name="color0" value="0.06"/>
                <float name="color1" value="0.4"/>
                <transform name="to_uv">
                    <scale x="6" y="3"/>
                </transform>
            </texture>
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
