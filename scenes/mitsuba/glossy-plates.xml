<?xml version="1.0" encoding="utf-8"?>
<!-- scenes/glossy-plates.json written by hand in Mitsuba 3 XML: the same camera, materials,
     spheres and quads (the quads' meshes come from scenes/mitsuba/make_gibench_meshes.py).
     tests/test_mitsuba_xml.cpp checks that both files load to the same scene. Mitsuba
     renders it too; its rough conductor's masking-shadowing term is the separable one, not
     gibench's height-correlated one (docs/scene-format.md, "BSDFs"). -->
<scene version="3.0.0">
  <default name="width" value="256"/>
  <default name="height" value="192"/>

  <sensor type="perspective">
    <float name="fov" value="42"/>
    <string name="fov_axis" value="y"/>
    <transform name="to_world">
      <lookat origin="0, 2, 10" target="0, 2.02499, 9.00031" up="0, 1, 0"/>
    </transform>
    <film type="hdrfilm">
      <integer name="width" value="$width"/>
      <integer name="height" value="$height"/>
      <rfilter type="box"/>
    </film>
  </sensor>

  <!-- twosided: gibench's materials reflect on both sides, Mitsuba's only on the front. -->
  <bsdf type="twosided" id="backdrop">
    <bsdf type="diffuse">
      <rgb name="reflectance" value="0.1, 0.1, 0.1"/>
    </bsdf>
  </bsdf>
  <bsdf type="twosided" id="lamp">
    <bsdf type="diffuse">
      <rgb name="reflectance" value="0, 0, 0"/>
    </bsdf>
  </bsdf>
  <bsdf type="twosided" id="plate_alpha_001">
    <bsdf type="roughconductor">
      <string name="distribution" value="ggx"/>
      <float name="alpha" value="0.01"/>
    </bsdf>
  </bsdf>
  <bsdf type="twosided" id="plate_alpha_005">
    <bsdf type="roughconductor">
      <string name="distribution" value="ggx"/>
      <float name="alpha" value="0.05"/>
    </bsdf>
  </bsdf>
  <bsdf type="twosided" id="plate_alpha_015">
    <bsdf type="roughconductor">
      <string name="distribution" value="ggx"/>
      <float name="alpha" value="0.15"/>
    </bsdf>
  </bsdf>
  <bsdf type="twosided" id="plate_alpha_035">
    <bsdf type="roughconductor">
      <string name="distribution" value="ggx"/>
      <float name="alpha" value="0.35"/>
    </bsdf>
  </bsdf>

  <!-- face_normals: the JSON quads have no shading normals. -->
  <shape type="obj">
    <string name="filename" value="meshes/glossy-plates-plate_alpha_001.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="plate_alpha_001"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="meshes/glossy-plates-plate_alpha_005.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="plate_alpha_005"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="meshes/glossy-plates-plate_alpha_015.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="plate_alpha_015"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="meshes/glossy-plates-plate_alpha_035.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="plate_alpha_035"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="meshes/glossy-plates-backdrop.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="backdrop"/>
  </shape>

  <!-- Four spheres of radius 0.05 to 0.9, each emitting about the same power. -->
  <shape type="sphere">
    <point name="center" value="-3, 6.6, -2.2"/>
    <float name="radius" value="0.05"/>
    <ref id="lamp"/>
    <emitter type="area"><rgb name="radiance" value="648, 550.8, 388.8"/></emitter>
  </shape>
  <shape type="sphere">
    <point name="center" value="-1, 6.6, -2.2"/>
    <float name="radius" value="0.15"/>
    <ref id="lamp"/>
    <emitter type="area"><rgb name="radiance" value="50.4, 72, 50.4"/></emitter>
  </shape>
  <shape type="sphere">
    <point name="center" value="1, 6.6, -2.2"/>
    <float name="radius" value="0.4"/>
    <ref id="lamp"/>
    <emitter type="area"><rgb name="radiance" value="6.075, 8.1, 10.125"/></emitter>
  </shape>
  <shape type="sphere">
    <point name="center" value="3, 6.6, -2.2"/>
    <float name="radius" value="0.9"/>
    <ref id="lamp"/>
    <emitter type="area"><rgb name="radiance" value="2, 1.4, 1.8"/></emitter>
  </shape>
</scene>
