# The MPC under a service name no other byte on the wire carries: security_test looks for it
# (JointCommand.sender) in packet captures of the unsecured and the secured stack.
service:
  name: mpc-canary-7f3a91c2
