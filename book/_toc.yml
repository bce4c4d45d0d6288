format: jb-book
root: intro
parts:
  - caption: The paper, reproduced
    chapters:
      - file: chapters/01_kinematics
      - file: chapters/02_data
      - file: chapters/03_mlp
      - file: chapters/04_rbf
      - file: chapters/05_errors
  - caption: Beyond the paper
    chapters:
      - file: chapters/06_speed
      - file: chapters/07_geometry
      - file: chapters/08_baselines
      - file: chapters/09_forward_kinematics
      - file: chapters/10_what_the_paper_ran
      - file: chapters/11_conditioning
      - file: chapters/12_learning_curves
      - file: chapters/13_compiled_speed
      - file: chapters/14_motion
  - caption: Verdict
    chapters:
      - file: chapters/15_report
      - file: references
      - file: architecture
      - file: api
