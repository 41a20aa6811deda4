<?xml version="1.0" encoding="utf-8"?>
<!-- Edges for the reconstruction filter: thin white bars at many angles, a disk and a ball
     against a black backdrop, lit from behind the camera. The film has no <rfilter>, so it
     gets Mitsuba 3's default, the gaussian of stddev 0.5 pixels; its reference shows how
     much that filter softens every edge (the box filter fails the reference check here). -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="48"/>
        </film>
    </sensor>

    <include filename="include/filter_edges_objects.xml"/>
</scene>
