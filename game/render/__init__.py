"""Drawing the fight: glTF fighters on the shared skeleton, the stage, the dithered mesh
shield, effects and the text overlay, with moderngl. Reads simulation state, never writes it.
"""
