<scene version="3.0.0">
  <default name="r" value="0.5"/>
  <integrator type="path"><integer name="max_depth" value="4"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/><string name="fov_axis" value="diagonal"/>
    <float name="near_clip" value="0.01"/>
    <transform name="to_world"><lookat origin="0, 1, -5" target="0, 1, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/><rfilter type="box"/></film>
  </sensor>
  <bsdf type="twosided" id="grey"><bsdf type="diffuse"><rgb name="reflectance" value="$r"/></bsdf></bsdf>
  <bsdf type="conductor" id="chrome"><spectrum name="specular_reflectance" value="0.9"/></bsdf>
  <bsdf type="dielectric" id="glass"><string name="int_ior" value="bk7"/><float name="ext_ior" value="1"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="5"/></transform><ref id="grey"/></shape>
  <shape type="cube"><transform name="to_world"><scale x="0.5" y="1" z="0.5"/><translate x="-1" y="1"/></transform><ref id="chrome"/></shape>
  <shape type="sphere"><point name="center" x="1" y="0.5" z="0"/><float name="radius" value="0.5"/><ref id="glass"/></shape>
  <shape type="disk"><boolean name="flip_normals" value="true"/><transform name="to_world"><matrix value="0.3 0 0 0 0 0 0.3 3 0 -0.3 0 0 0 0 0 1"/></transform>
    <emitter type="area"><rgb name="radiance" value="10, 9, 8"/></emitter></shape>
  <emitter type="point"><point name="position" value="2, 3, -2"/><rgb name="intensity" value="5"/></emitter>
  <emitter type="directional"><vector name="direction" x="0" y="-1" z="1"/><rgb name="irradiance" value="1"/></emitter>
  <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
</scene>
