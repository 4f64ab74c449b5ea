<?xml version="1.0"?>
<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film></sensor>
  <shape type="obj"><string name="filename" value="mesh.obj"/>
    <bsdf type="twosided"><bsdf type="principled"><rgb name="base_color" value="0.8, 0.5, 0.2"/>
      <float name="metallic" value="0.3"/><float name="spec_trans" value="0.4"/><float name="roughness" value="0.2"/>
      <float name="anisotropic" value="0.5"/><float name="sheen" value="0.1"/></bsdf></bsdf></shape>
  <shape type="obj"><string name="filename" value="mesh.obj"/>
    <bsdf type="principled"><texture type="checkerboard" name="metallic"/><texture type="checkerboard" name="roughness"/>
      <texture type="checkerboard" name="base_color"/><float name="spec_trans" value="1"/><float name="eta" value="0.7"/></bsdf></shape>
  <shape type="obj"><string name="filename" value="mesh.obj"/>
    <bsdf type="blendbsdf"><bsdf type="principled"><float name="specular" value="0"/><float name="spec_trans" value="0.5"/></bsdf>
      <bsdf type="principled"><float name="metallic" value="1"/></bsdf></bsdf>
    <emitter type="area"><rgb name="radiance" value="1, 1, 1"/></emitter></shape>
  <emitter type="point"><point name="position" x="0" y="0" z="2"/></emitter>
</scene>
