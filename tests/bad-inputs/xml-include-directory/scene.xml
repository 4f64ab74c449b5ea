<scene version="0.6.0">
  <include filename="."/>
</scene>
