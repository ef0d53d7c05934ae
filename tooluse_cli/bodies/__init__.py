"""The robot, the rake, the toy and the table as numbers, with no simulator: the iCub arm's DH
chain and Table I (kinematics), the SDF models and their dimensions (modelgen), and the states
a trial starts from and ends in (state). The config and the lab's imagination use these;
only `tooluse_cli.sim` builds Drake worlds from them."""
