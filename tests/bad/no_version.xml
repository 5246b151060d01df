<scene>
</scene>
