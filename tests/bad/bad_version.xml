<scene version="three">
</scene>
