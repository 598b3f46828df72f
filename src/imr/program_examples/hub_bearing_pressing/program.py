# Program for the wheel hub press-fit cell: function calls P_C, wrapper functions P_W and
# execution functions P_E. The feeder robot has no camera and photographs the parts tray
# with the camera mounted over it; the press robot carries a handheld camera and an
# assembly tool (no screwdriver). The hub the parts go onto is already in the fixture.


def transport_1(workpiece_name, machine_1, machine_2, robot):
    # Photograph machine 1 with the camera mounted over it.
    image = control_device(robot, 'camera', 'on', machine_1)
    # Detect the part, compute its picking point and move there.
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


def assemble_1(workpiece_name, machine_1, robot):
    # Move to the photo point of the fixture and photograph it with the handheld camera.
    photo_point_robot = convert_to_robot(robot, machine_1['Points']['Photo_Point'])
    photo_path = motion_plan(robot, photo_point_robot)
    move_by_path(robot, photo_path)
    image = control_device(robot, 'camera', 'on', machine_1)
    # Detect the part, compute its assembly pose on the hub and move there.
    part = detect_object(image, workpiece_name)
    pose = compute_assembly_pose(robot, part)
    pose_path = motion_plan(robot, pose)
    move_by_path(robot, pose_path)
    # Press the part in with the assembly tool.
    control_device(robot, 'assembly_tool', 'on', machine_1)
    insert_part(robot, pose)
    control_device(robot, 'assembly_tool', 'off', machine_1)
    # Return home.
    home_path = motion_plan(robot, 'home')
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    assemble_1(workpiece, machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    assemble_1(workpiece, machine_1, robot)


operation1("Transport", "Bearing 1", "Parts tray", "Press-fit fixture", "Feeder robot")
operation2("Assemble", "Bearing 1", "Press-fit fixture", None, "Press robot")
operation3("Transport", "Seal 1", "Parts tray", "Press-fit fixture", "Feeder robot")
operation4("Assemble", "Seal 1", "Press-fit fixture", None, "Press robot")
