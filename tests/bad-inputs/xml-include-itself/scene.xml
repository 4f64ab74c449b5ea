<scene version="0.6.0">
  <shape type="cube"/>
  <include filename="scene.xml"/>
</scene>
