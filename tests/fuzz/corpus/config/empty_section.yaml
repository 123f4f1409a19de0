gait:
