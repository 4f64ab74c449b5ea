<?xml version="1.0"?>
<scene version="0.6.0">
  <default name="res" value="16"/>
  <sensor type="perspective"><float name="fov" value="45"/><string name="fovAxis" value="y"/>
    <transform name="toWorld"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/><rotate y="1" angle="10"/><scale value="1"/><translate x="0.1"/></transform>
    <film type="hdrfilm"><integer name="width" value="$res"/><integer name="height" value="$res"/></film></sensor>
  <bsdf type="twosided" id="a"><bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.2"/><string name="intIOR" value="bk7"/></bsdf></bsdf>
  <bsdf type="bumpmap" id="b"><texture type="scale"><float name="scale" value="0.1"/><texture type="bitmap"><string name="filename" value="h.png"/></texture></texture><bsdf type="conductor"><string name="material" value="Au"/></bsdf></bsdf>
  <shape type="obj"><string name="filename" value="mesh.obj"/><ref id="a"/></shape>
  <shape type="sphere"><point name="center" x="0" y="0" z="0"/><float name="radius" value="0.5"/><bsdf type="mask"><float name="opacity" value="0.5"/><bsdf type="dielectric"/></bsdf></shape>
  <shape type="rectangle"><transform name="toWorld"><matrix value="1 0 0 0 0 1 0 0 0 0 1 2 0 0 0 1"/></transform><emitter type="area"><rgb name="radiance" value="1, 1, 1"/></emitter></shape>
  <include filename="part.xml"/>
  <emitter type="sunsky"><vector name="sunDirection" x="0" y="1" z="1"/><integer name="resolution" value="16"/></emitter>
  <emitter type="spot"><transform name="toWorld"><lookat origin="0, 2, 0" target="0, 0, 0" up="1, 0, 0"/></transform></emitter>
</scene>
