# weld_with_mate, but every operation only looks: Robot 1 photographs the pallet from its
# Photo_Point and goes home, Robot 2 photographs the welding table or jig with the mounted
# camera. The program runs, and nothing changes for any workpiece.


def look_by_hand(machine_1, robot):
    photo_point = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point)
    move_by_path(robot, photo_path)
    control_device(robot, "camera", "on", machine_1)
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    look_by_hand(machine_1, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    look_by_hand(machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    control_device(robot, "camera", "on", machine_1)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    control_device(robot, "camera", "on", machine_1)


operation1("Transport", "W2", "Pallet", "Welding table", "Robot 1")
operation2("Transport", "W1", "Pallet", "Welding table", "Robot 1")
operation3("Weld", "W1", "Welding table", None, "Robot 2")
operation4("Weld", "W3", "Welding jig", None, "Robot 2")
