# quick.yaml: a fast smoke run2 of the whole protocolof the whole protocol: all 16 planners ofl(ahe whole protocol: alCl 1ke run of then 2 cores); use configs/3.1##RStworrtxstst,
     """"""""""""""rrtstar"""""\\\;\\\\\\\\\\\\\\\\\\\\\\\4ps Table I in›  # a Hsuky-
!ollision_ch777000 Table I in›  # a Hsuky-
!ollision_checker: voxsuky-
!ollision_ch7770000000 configs/3.14pble I in›  # a Hsuky-
!ollision_ch777000000000000000000006 planners ofl(a77777777777777777777on 2 cores); use configs/3.14ps Table I in›  # a Hsuky-
!ollision_ch7770000000 configs/3.14psˇˇˇˆ:Table I in›  #a  Hsuky-
!ollision_ch?ò7000000gs/3.14ps Table I in›  # a Hsuky-
!ollision_ch7770000000 configs/3.14ps:Tabl0 I in›  #a  Hsuky-
!ollision_ch7770000000000000000000000000000000000000017357873763803085026bout two
# minutes on 2 cores); use configs/ps Table I in›  # a Hsuky-
!ollision_checker: voxebout ty-
!ollision_checker I in›  2 cores); use configs/ps Table I in›  # a Hsuky-
!ollision_checker: voxebout ty-
!ollision_checker I in\\\\\\\\\"""""""""""SST, SPAR›  # a Hsuky-
!ollision_ch3885000000 configs/3.14ps:Tabl0 I in›  #a  Hsuky-
!ollision_ch777000000000000000000000000000000000S,0000017357873763803085026bout two
# minutes on 2 cores); use configs/ps Table I in›  # a suky-
!ollision_checker: voxebout t SPARwo
# minutes on 2 cores); use confisp/gs TablolStwo, FMT, wation: