<?xml version="1.0" encoding="utf-8"?>
<!-- exported from cornell-box.json by tools/export_mitsuba.py -->
<scene version="0.6.0">
  <sensor type="perspective">
    <string name="fovAxis" value="y"/>
    <float name="fov" value="45"/>
    <transform name="toWorld">
      <lookat origin="-0.0439815, -4.12529, 0.222539" target="-0.0370953, -3.12678, 0.168323" up="0.000373896, 0.0542148, 0.998529"/>
    </transform>
    <film type="hdrfilm">
      <integer name="width" value="512"/>
      <integer name="height" value="512"/>
      <rfilter type="box"/>
    </film>
  </sensor>
  <shape type="obj">
    <string name="filename" value="mesh0_white.obj"/>
    <boolean name="faceNormals" value="true"/>
    <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.803922, 0.803922, 0.803922"/></bsdf></bsdf>
  </shape>
  <shape type="obj">
    <string name="filename" value="mesh0_green.obj"/>
    <boolean name="faceNormals" value="true"/>
    <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.156863, 0.803922, 0.172549"/></bsdf></bsdf>
  </shape>
  <shape type="obj">
    <string name="filename" value="mesh0_red.obj"/>
    <boolean name="faceNormals" value="true"/>
    <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.803922, 0.152941, 0.152941"/></bsdf></bsdf>
  </shape>
  <shape type="obj">
    <string name="filename" value="mesh0_light.obj"/>
    <boolean name="faceNormals" value="true"/>
    <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf></bsdf>
    <emitter type="area"><rgb name="radiance" value="25.0333, 25.0333, 25.0333"/></emitter>
  </shape>
</scene>
