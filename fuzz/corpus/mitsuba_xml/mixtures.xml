<?xml version="1.0"?>
<scene version="0.6.0">
  <sensor type="perspective"><float name="fov" value="60"/>
    <transform name="toWorld"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film></sensor>
  <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.8, 0.1, 0.1"/></bsdf>
  <shape type="obj"><string name="filename" value="mesh.obj"/>
    <bsdf type="bumpmap"><texture type="checkerboard"/>
      <bsdf type="blendbsdf"><texture type="checkerboard" name="weight"/>
        <ref id="red"/><bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf></bsdf></bsdf></shape>
  <shape type="obj"><string name="filename" value="mesh.obj"/>
    <bsdf type="mixturebsdf"><string name="weights" value="0.2, 0.3, 0.1"/>
      <bsdf type="diffuse"/><bsdf type="blendbsdf"><float name="weight" value="0.3"/><bsdf type="plastic"/>
        <bsdf type="dielectric"/></bsdf><bsdf type="mask"><float name="opacity" value="0.5"/><bsdf type="diffuse"/></bsdf></bsdf></shape>
  <shape type="obj"><string name="filename" value="mesh.obj"/>
    <bsdf type="coating"><bsdf type="blendbsdf"><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf></bsdf>
    <emitter type="area"><rgb name="radiance" value="1, 1, 1"/></emitter></shape>
  <emitter type="point"><point name="position" x="0" y="0" z="2"/></emitter>
</scene>
