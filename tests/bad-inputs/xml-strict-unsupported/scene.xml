<?xml version="1.0"?>
<scene version="0.6.0">
  <sensor type="perspective"><float name="fov" value="40"/><transform name="toWorld"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
  <shape type="obj"><string name="filename" value="mesh.obj"/><bsdf type="diffuse"/></shape>
  <emitter type="point"><point name="position" x="0" y="0" z="1"/></emitter>
  <shape type="hair"/>
</scene>
