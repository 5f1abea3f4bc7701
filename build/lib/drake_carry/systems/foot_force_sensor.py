"""FootForceSensor: vertical contact force on each foot from the plant's contact results."""

from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector, LeafSystem


class FootForceSensor(LeafSystem):
    """Input `contact_results`; output `foot_fz` [left, right] (N, world z, on the feet)."""

    def __init__(self, left_foot: BodyIndex, right_foot: BodyIndex):
        super().__init__()
        self.feet = (left_foot, right_foot)
        self.DeclareAbstractInputPort("contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareVectorOutputPort("foot_fz", 2, self._calc)

    def _calc(self, context, output: BasicVector) -> None:
        results = self.get_input_port().Eval(context)
        fz = [0.0, 0.0]
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            force = info.contact_force()[2]  # on body B
            for k, foot in enumerate(self.feet):
                if info.bodyB_index() == foot:
                    fz[k] += force
                elif info.bodyA_index() == foot:
                    fz[k] -= force
        output.SetFromVector(fz)
