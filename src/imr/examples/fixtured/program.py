def transport_1(workpiece_name, machine_1, machine_2, robot):
    # Path in process tree:
    # Start -> Node 18 -> Node 5 -> Node 7 -> Node 16 -> End.
    # Node 18. No camera: the part sits in a fixed nest; move to its taught picking point.
    picking_point = taught_point(robot, machine_1, workpiece_name)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    # Node 5. Grasp with the vacuum gripper (the robot has no magnetic gripper).
    control_device(robot, 'vacuum_gripper', 'on', machine_1)
    # Node 7. Move to the place point of machine 2 and release the vacuum gripper.
    place_point_robot = convert_to_robot(robot, machine_2['Points']['Place_Point'])
    place_path = motion_plan(robot, place_point_robot)
    move_by_path(robot, place_path)
    control_device(robot, 'vacuum_gripper', 'off', machine_2)
    # Node 16. Return home.
    home_path = motion_plan(robot, 'home')
    move_by_path(robot, home_path)


def polish_1(workpiece_name, machine_1, robot):
    # Path in process tree:
    # Start -> Node 19 -> Node 9 -> Node 16 -> End.
    # Node 19. No camera: move to the start of the polishing trajectory taught on the fixture.
    trajectory = taught_path(robot, machine_1, workpiece_name, 'polish')
    start_path = motion_plan(robot, trajectory)
    move_by_path(robot, start_path)
    # Node 9. Polish along the trajectory with the polishing tool.
    control_device(robot, 'polishing_tool', 'on', machine_1)
    polish_along(robot, trajectory)
    control_device(robot, 'polishing_tool', 'off', machine_1)
    # Node 16. Return home.
    home_path = motion_plan(robot, 'home')
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    polish_1(workpiece, machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    polish_1(workpiece, machine_1, robot)


def operation6(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


operation1("Transport", "H1", "Tray", "Polishing fixture", "Loader")
operation2("Polish", "H1", "Polishing fixture", None, "Polisher")
operation3("Transport", "H1", "Polishing fixture", "Conveyor belt", "Loader")
operation4("Transport", "H2", "Tray", "Polishing fixture", "Loader")
operation5("Polish", "H2", "Polishing fixture", None, "Polisher")
operation6("Transport", "H2", "Polishing fixture", "Conveyor belt", "Loader")
