# Program for the single-robot bracket beveling cell: function calls P_C, wrapper
# functions P_W and execution functions P_E. Robot 1 carries a vacuum gripper, a beveling
# tool and a handheld camera; no machine has a mounted camera, so every photo is taken
# with the handheld camera from the photo point of the machine.


def transport_1(workpiece_name, machine_1, machine_2, robot):
    # Move to the photo point of machine 1 and photograph it with the handheld camera.
    photo_point_robot = convert_to_robot(robot, machine_1['Points']['Photo_Point'])
    photo_path = motion_plan(robot, photo_point_robot)
    move_by_path(robot, photo_path)
    image = control_device(robot, 'camera', 'on', machine_1)
    # Detect the bracket, compute its picking point and move there.
    workpiece = detect_object(image, workpiece_name)
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    # Grasp it with the vacuum gripper.
    control_device(robot, 'vacuum_gripper', 'on', machine_1)
    # Move to the place point of machine 2 and release the vacuum gripper.
    place_point_robot = convert_to_robot(robot, machine_2['Points']['Place_Point'])
    place_path = motion_plan(robot, place_point_robot)
    move_by_path(robot, place_path)
    control_device(robot, 'vacuum_gripper', 'off', machine_2)
    # Return home.
    home_path = motion_plan(robot, 'home')
    move_by_path(robot, home_path)


def bevel_1(workpiece_name, machine_1, robot):
    # Move to the photo point of the beveling station and photograph it with the handheld camera.
    photo_point_robot = convert_to_robot(robot, machine_1['Points']['Photo_Point'])
    photo_path = motion_plan(robot, photo_point_robot)
    move_by_path(robot, photo_path)
    image = control_device(robot, 'camera', 'on', machine_1)
    # Detect the edge to bevel and move to its start.
    edge = detect_bevel_edge(image, workpiece_name)
    edge_path = motion_plan(robot, edge)
    move_by_path(robot, edge_path)
    # Bevel along the edge with the beveling tool.
    control_device(robot, 'beveling_tool', 'on', machine_1)
    bevel_along_edge(robot, edge)
    control_device(robot, 'beveling_tool', 'off', machine_1)
    # Return home.
    home_path = motion_plan(robot, 'home')
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    bevel_1(workpiece, machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    bevel_1(workpiece, machine_1, robot)


def operation6(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation7(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation8(operation_type, workpiece, machine_1, machine_2, robot):
    bevel_1(workpiece, machine_1, robot)


def operation9(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


operation1("Transport", "W1", "Blank pallet", "Beveling station A", "Robot 1")
operation2("Bevel", "W1", "Beveling station A", None, "Robot 1")
operation3("Transport", "W1", "Beveling station A", "Finished parts bin", "Robot 1")
operation4("Transport", "W2", "Blank pallet", "Beveling station A", "Robot 1")
operation5("Bevel", "W2", "Beveling station A", None, "Robot 1")
operation6("Transport", "W2", "Beveling station A", "Finished parts bin", "Robot 1")
operation7("Transport", "W3", "Blank pallet", "Beveling station A", "Robot 1")
operation8("Bevel", "W3", "Beveling station A", None, "Robot 1")
operation9("Transport", "W3", "Beveling station A", "Finished parts bin", "Robot 1")
