"""`TableLegForces`: how much of the table each leg puts on the floor."""

from pydrake.common.value import AbstractValue
from pydrake.geometry import GeometryId
from pydrake.multibody.plant import ContactResults
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector, Context, LeafSystem


class TableLegForces(LeafSystem):
    """Input `contact_results` (the plant's); output `leg_forces` (one per geometry of
    `legs`, all on the body `table`: N, the world-z contact force on that leg, positive
    when it presses on what it stands on). Only the table's contacts are read
    (a pair's geometries cost 5 us to read, its bodies 1). Optional input
    `table_contact_force` (6: the plant's generalized contact forces on the table's model
    instance): where it is zero, nothing touches the table and the contact results are
    not read (a carried table's; 30-90 us a tick)."""

    def __init__(self, legs: list[GeometryId], table: BodyIndex) -> None:
        super().__init__()
        self._legs = {leg: k for k, leg in enumerate(legs)}
        self._table = table
        self._results = self.DeclareAbstractInputPort("contact_results",
                                                      AbstractValue.Make(ContactResults()))
        self._touching = self.DeclareVectorInputPort("table_contact_force", 6)
        self.DeclareVectorOutputPort("leg_forces", len(legs), self._calc,
                                     {self.all_input_ports_ticket()})

    def _calc(self, context: Context, output: BasicVector) -> None:
        forces = [0.0] * len(self._legs)
        if self._touching.HasValue(context) and not self._touching.Eval(context).any():
            output.SetFromVector(forces)
            return
        results = self._results.Eval(context)
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            if self._table != info.bodyA_index() and self._table != info.bodyB_index():
                continue
            pair = info.point_pair()
            force_on_b = info.contact_force()[2]
            if pair.id_B in self._legs:
                forces[self._legs[pair.id_B]] += force_on_b
            if pair.id_A in self._legs:
                forces[self._legs[pair.id_A]] -= force_on_b
        output.SetFromVector(forces)
