<?xml version="1.0"?>
<scene version="0.6.0">
  <sensor type="perspective"><float name="fov" value="45"/>
    <film type="hdrfilm"><integer name="width" value="11111111111111111111116"/><integer name="height" value="16"/></film></sensor>
  <shape type="obj"><string name="filename" value="mesh.obj"/><bsdf type="diffuse"/></shape>
  <emitter type="point"><point name="position" x="0" y="0" z="1"/></emitter>
</scene>
