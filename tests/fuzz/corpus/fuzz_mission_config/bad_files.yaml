camera:
  intrinsics: camera/missing.yaml
  base_layout: ../configs/setting1.yaml
  target_layout: /nonexistent/target.yaml
  parallel_render: maybe
