<?xml version="1.0" encoding="utf-8"?>
<!-- scenes/cornell-box.json written by hand in Mitsuba 3 XML: the same camera, materials and
     quads (the meshes come from scenes/mitsuba/make_gibench_meshes.py).
     tests/test_mitsuba_xml.cpp checks that both files load to the same scene. -->
<scene version="3.0.0">
  <default name="resolution" value="256"/>

  <sensor type="perspective">
    <float name="fov" value="39.3077"/>
    <string name="fov_axis" value="y"/>
    <transform name="to_world">
      <lookat origin="278, 273, -800" target="278, 273, -799" up="0, 1, 0"/>
    </transform>
    <film type="hdrfilm">
      <integer name="width" value="$resolution"/>
      <integer name="height" value="$resolution"/>
      <rfilter type="box"/>
    </film>
  </sensor>

  <bsdf type="diffuse" id="white">
    <rgb name="reflectance" value="0.725, 0.71, 0.68"/>
  </bsdf>
  <bsdf type="diffuse" id="red">
    <rgb name="reflectance" value="0.63, 0.065, 0.05"/>
  </bsdf>
  <bsdf type="diffuse" id="green">
    <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
  </bsdf>
  <bsdf type="twosided" id="light">
    <bsdf type="diffuse">
      <rgb name="reflectance" value="0.78, 0.78, 0.78"/>
    </bsdf>
  </bsdf>

  <!-- face_normals: the JSON quads have no shading normals (Mitsuba would compute smooth
       vertex normals for an OBJ without them). -->
  <shape type="obj">
    <string name="filename" value="meshes/cornell-white.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="white"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="meshes/cornell-red.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="red"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="meshes/cornell-green.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref id="green"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="meshes/cornell-light.obj"/>
    <boolean name="face_normals" value="true"/>
    <ref name="bsdf" id="light"/>
    <emitter type="area">
      <rgb name="radiance" value="17, 12, 4"/>
    </emitter>
  </shape>
</scene>
