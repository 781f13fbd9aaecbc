"""Drawing the fight: glTF fighters on the shared skeleton, the stage, the dithered mesh
shield, effects and the text overlay, with moderngl. Reads the match's views
(`game.sim.view.MatchView`), never the simulation's components, and writes nothing back.
"""
