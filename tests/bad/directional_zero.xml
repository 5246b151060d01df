<scene version="3.0.0">
<emitter type="directional"><vector name="direction" value="0, 0, 0"/></emitter>
</scene>
