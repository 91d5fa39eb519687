# expect: :2:
- just
- a list
