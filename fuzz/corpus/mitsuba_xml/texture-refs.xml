<?xml version="1.0"?>
<scene version="0.6.0">
  <texture type="checkerboard" id="checks"><rgb name="color0" value="0.9, 0.1, 0.1"/>
    <transform name="to_uv"><scale x="8" y="4"/><translate x="0.25"/></transform></texture>
  <shape type="shapegroup" id="g"><shape type="obj"><string name="filename" value="mesh.obj"/>
    <bsdf type="roughplastic"><ref name="diffuse_reflectance" id="checks"/><ref name="alpha" id="checks"/></bsdf>
    <ref name="interior" id="fog"/></shape></shape>
  <shape type="instance"><ref id="g"/><transform name="toWorld"><scale x="-1"/></transform></shape>
  <shape type="cube"><bsdf type="bumpmap"><ref id="checks"/><float name="scale" value="0.5"/><bsdf type="diffuse"/></bsdf></shape>
  <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
    <rfilter type="tent"><float name="radius" value="1.5"/></rfilter></film></sensor>
  <emitter type="point"><spectrum name="intensity" value="400:1, 700:2"/></emitter>
</scene>
